// A running node's XML-RPC slave API, as rosnode uses it: its process id (to kill it the way a
// crash would) and a shutdown request (what `rosnode kill` sends).
#pragma once

#include <ros/master.h>
#include <ros/network.h>
#include <ros/ros.h>
#include <xmlrpcpp/XmlRpcClient.h>

#include <string>

namespace quadruped_launch_test {

// Calls method(caller_id[, argument]) on the node named name; false (and *why) if it cannot.
inline bool callNode(const std::string& name, const std::string& method, const std::string* argument,
                     XmlRpc::XmlRpcValue* response, std::string* why) {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  args[1] = name;
  if (!ros::master::execute("lookupNode", args, result, payload, true)) {
    *why = "the master does not know " + name;
    return false;
  }
  std::string host;
  uint32_t port = 0;
  if (!ros::network::splitURI(static_cast<std::string>(payload), host, port)) {
    *why = "bad URI " + static_cast<std::string>(payload);
    return false;
  }
  XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
  XmlRpc::XmlRpcValue request;
  request[0] = ros::this_node::getName();
  if (argument) request[1] = *argument;
  if (!client.execute(method.c_str(), request, *response) || client.isFault()) {
    *why = "the " + method + " call to " + name + " failed";
    return false;
  }
  return true;
}

// Asks a node to shut down (what rosnode kill does); false if it cannot.
inline bool shutdownNode(const std::string& name, const std::string& reason, std::string* why) {
  XmlRpc::XmlRpcValue response;
  return callNode(name, "shutdown", &reason, &response, why);
}

// The process id of a node; -1 (and *why) if it cannot be asked.
inline int pidOfNode(const std::string& name, std::string* why) {
  XmlRpc::XmlRpcValue response;
  if (!callNode(name, "getPid", nullptr, &response, why)) return -1;
  // [code, status message, pid]
  if (response.getType() != XmlRpc::XmlRpcValue::TypeArray || response.size() < 3 ||
      response[2].getType() != XmlRpc::XmlRpcValue::TypeInt) {
    *why = "getPid of " + name + " answered " + response.toXml();
    return -1;
  }
  return static_cast<int>(response[2]);
}

}  // namespace quadruped_launch_test
