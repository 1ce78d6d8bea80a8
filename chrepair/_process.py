"""Child processes that must not outlive the process that started them."""
import ctypes
import os
import signal

PR_SET_PDEATHSIG = 1


def die_with_parent(parent_pid):
    """Have the kernel kill this process when its parent dies (Linux), so that a killed run leaves no orphans.

    ``parent_pid`` is the parent's pid as the parent passed it: when the
    parent died before this call, the process exits at once.
    """
    try:
        ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGKILL)
    except (OSError, AttributeError):
        return
    if os.getppid() != parent_pid:
        os._exit(1)
