#!/usr/bin/env python3
"""roslaunch, with the exit status of the nodes it ran.

roslaunch itself (1.15) exits 0 when a required node dies, even of an error, so a script cannot
tell a training run that ended on its budget from one whose learner failed. This runs roslaunch's
own main() with the same arguments and, at its end, exits 1 naming every node that died on its
own with a non-zero exit code (nodes stopped by roslaunch's shutdown do not count); else it
keeps roslaunch's status.

    rosrun quadruped_launch roslaunch_checked.py quadruped_launch train.launch [arg:=value ...]
"""
import sys

import roslaunch
import roslaunch.parent
import roslaunch.pmon

_deaths = []


class _DeathListener(roslaunch.pmon.ProcessListener):
    def process_died(self, process_name, exit_code):
        _deaths.append((process_name, exit_code))


_start_pm = roslaunch.parent.ROSLaunchParent._start_pm


def _start_pm_with_listener(self):
    _start_pm(self)
    self.pm.add_process_listener(_DeathListener())


def main(argv):
    roslaunch.parent.ROSLaunchParent._start_pm = _start_pm_with_listener
    status = 0
    try:
        roslaunch.main(['roslaunch'] + argv)
    except SystemExit as e:
        status = e.code if isinstance(e.code, int) else (0 if e.code is None else 1)
    failed = [(name, code) for name, code in _deaths if code]
    for name, code in failed:
        sys.stderr.write('roslaunch_checked: node %s exited with code %s\n' % (name, code))
    if failed and status == 0:
        status = 1
    return status


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
