#!/usr/bin/env python3
"""A policy file (export_policy; the format in quadruped_mpo/doc/policy_file.md) read with numpy
alone, and the mean action it gives for an observation.

    read_policy.py POLICY_FILE                      the header, as key: value lines
    read_policy.py POLICY_FILE --observation=X,...  the mean action (and the actuator controls)

As a module: policy = PolicyFile(path); policy.mean(observation) -> the action (the network's
mean, before the action mapping), policy.controls(action) -> what the actuators receive.
"""

import argparse
import struct
import sys
import zlib

import numpy as np

MAGIC = b"QMPOPOLF"
VERSION = 1


class PolicyFileError(ValueError):
    pass


def _ints(text):
    return [int(x) for x in text.split(",")] if text else []


def _floats(text):
    return [float(x) for x in text.split(",")] if text else []


class PolicyFile:
    def __init__(self, path):
        with open(path, "rb") as f:
            data = f.read()
        fail = lambda what: PolicyFileError("policy file '%s' %s" % (path, what))
        if len(data) < 8 + 4 + 4 + 8 + 4:
            raise fail("is truncated (%d bytes)" % len(data))
        if data[:8] != MAGIC:
            raise fail("is not a policy file (bad magic)")
        (stored_crc,) = struct.unpack("<I", data[-4:])
        (version, header_bytes) = struct.unpack("<II", data[8:16])
        if version != VERSION:
            raise fail("has format version %d, this reader %d" % (version, VERSION))
        if zlib.crc32(data[:-4]) & 0xFFFFFFFF != stored_crc:
            raise fail("is corrupt (CRC-32 mismatch)")
        at = 16 + header_bytes
        if at + 8 > len(data) - 4:
            raise fail("is truncated in its header")
        self.header = dict(line.split("=", 1) for line in data[16:at].decode("utf-8").splitlines())
        (count,) = struct.unpack("<Q", data[at:at + 8])
        if at + 8 + 4 * count != len(data) - 4:
            raise fail("has %d parameters but %d bytes for them" % (count, len(data) - 4 - at - 8))
        flat = np.frombuffer(data[at + 8:at + 8 + 4 * count], dtype="<f4").astype(np.float32)
        h = self.header
        self.observation_dim, self.action_dim = int(h["observation_dim"]), int(h["action_dim"])
        self.layers = _ints(h["policy_layers"])
        self.init_stddev, self.min_stddev = float(h["init_stddev"]), float(h["min_stddev"])
        self.epsilon = float(h["layer_norm_epsilon"])
        self.symmetrised = h["symmetrised"] == "1"
        self.action_space = h["action_space"]
        self.low, self.high = np.array(_floats(h["action_low"])), np.array(_floats(h["action_high"]))
        self.observation_mirror = (np.array(_ints(h["observation_mirror_permutation"])),
                                   np.array(_ints(h["observation_mirror_signs"]), dtype=np.float32))
        self.action_mirror = (np.array(_ints(h["action_mirror_permutation"])),
                              np.array(_ints(h["action_mirror_signs"]), dtype=np.float32))
        # observation_normalization: clip((s - shift) * scale, -clip, clip) before the network.
        self.observation_shift = self.observation_scale = None
        if "observation_shift" in h or "observation_scale" in h or "observation_clip" in h:
            self.observation_shift = np.array(_floats(h["observation_shift"]), dtype=np.float32)
            self.observation_scale = np.array(_floats(h["observation_scale"]), dtype=np.float32)
            self.observation_clip = np.float32(float(h["observation_clip"]))
            if self.observation_shift.shape != (self.observation_dim,) or \
                    self.observation_scale.shape != (self.observation_dim,):
                raise fail("has an observation normaliser that is not of observation_dim entries")
        # The environment steps each mean action is held for (absent: 1).
        text = h.get("action_repeat", "1")
        if not text.isdigit() or not 1 <= int(text) <= 1000:
            raise fail("has action_repeat %s (1 to 1000)" % text)
        self.action_repeat = int(text)
        # Mlp's flat layout: W0 (column-major) b0 gain offset, then W b of every further layer.
        sizes = [self.observation_dim] + self.layers + [2 * self.action_dim]
        self.weights, self.biases, at = [], [], 0
        for layer, (cols, rows) in enumerate(zip(sizes[:-1], sizes[1:])):
            self.weights.append(flat[at:at + rows * cols].reshape(cols, rows).T)
            at += rows * cols
            self.biases.append(flat[at:at + rows])
            at += rows
            if layer == 0:
                self.gain, self.offset = flat[at:at + rows], flat[at + rows:at + 2 * rows]
                at += 2 * rows
        if at != count:
            raise fail("has %d parameters where its layers need %d" % (count, at))

    def _network(self, s):
        """The network's mean at observation s (float32, as the C++ forward pass)."""
        if self.observation_shift is not None:
            s = np.clip((s - self.observation_shift) * self.observation_scale,
                        -self.observation_clip, self.observation_clip)
        x = self.weights[0] @ s + self.biases[0]
        x = x - x.mean()
        x = x / np.sqrt(np.float32((x * x).mean()) + np.float32(self.epsilon))
        x = np.tanh(x * self.gain + self.offset)
        for w, b in zip(self.weights[1:-1], self.biases[1:-1]):
            x = w @ x + b
            x = np.where(x > 0, x, np.expm1(np.minimum(x, 0)))
        out = self.weights[-1] @ x + self.biases[-1]
        return out[:self.action_dim]

    def mean(self, observation):
        s = np.asarray(observation, dtype=np.float32)
        if s.shape != (self.observation_dim,):
            raise ValueError("an observation has %d entries, got shape %s" % (self.observation_dim, s.shape))
        m = self._network(s)
        if self.symmetrised:
            perm_s, sign_s = self.observation_mirror
            perm_a, sign_a = self.action_mirror
            mirrored = self._network(sign_s * s[perm_s])
            m = (m + sign_a * mirrored[perm_a]) / np.float32(2)
        return m

    def controls(self, action):
        a = np.asarray(action, dtype=np.float64)
        if self.action_space == "canonical":
            return self.low + (np.clip(a, -1, 1) + 1) / 2 * (self.high - self.low)
        return np.clip(a, self.low, self.high)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("policy_file")
    parser.add_argument("--observation", help="comma-separated observation: print the mean action for it")
    args = parser.parse_args(argv)
    try:
        policy = PolicyFile(args.policy_file)
    except (OSError, PolicyFileError) as e:
        print("read_policy: %s" % e, file=sys.stderr)
        return 1
    if args.observation is None:
        for key, value in policy.header.items():
            print("%s: %s" % (key, value if len(value) < 200 else value[:200] + "..."))
        return 0
    try:
        observation = [float(x) for x in args.observation.split(",")]
        action = policy.mean(observation)
    except ValueError as e:
        print("read_policy: --observation: %s" % e, file=sys.stderr)
        return 2
    print("mean_action: " + ",".join("%.9g" % x for x in action))
    print("controls: " + ",".join("%.9g" % x for x in policy.controls(action)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
