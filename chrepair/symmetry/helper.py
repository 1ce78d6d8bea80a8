"""The detector's second process: independent per-candidate work shared between two processes.

The votes of the candidates, their coarse registrations and the final
refinements do not depend on one another, and the sampling of the surface
for the score does not depend on the spectrum.  :class:`Helper` runs such
work in one helper process (``python -m chrepair.symmetry._helper_process``)
while this process does the rest, so a detection uses both cores of a small
machine.  Each piece of work is the same function on the same arrays in
either process, so the result does not depend on which process did it (a
test compares them bit for bit).

Only plain data crosses: arrays, dataclasses of arrays, and objects that
pickle as the arrays they are built from (:class:`~.features.VotingSamples`,
:class:`~.registration.MirrorRegistration` rebuild their k-d trees).  The
helper ignores Ctrl-C (this process decides) and dies with this process.

How many processes a detection uses is :func:`chrepair._threads.detect_processes`
(``CHREPAIR_DETECT_PROCESSES``); with one, the same functions run here in
the same order as without a helper.

Starting the helper costs about half a second (Python and the detector's
imports), as long as half the detection's own spectrum.  A helper
that ends its work cleanly is therefore kept, idle, for the next detection
of this process, and :func:`start_helper` starts one early (the repair does
it once its inputs are read, so the start-up runs beside the merge).
:func:`stop_helper` ends an idle helper (killed: idle, it has nothing to
finish); it also ends when this process does.
"""
import atexit
import collections
import os
import pickle
import queue
import select
import struct
import subprocess
import sys
import threading
import time
from pathlib import Path

from .._threads import detect_processes

_HEADER = struct.Struct("<Q")
#: Items of a :meth:`Helper.map` queued in the helper at once: one at work, one
#: waiting, so it is never idle while this process works on its own items.
QUEUED_ITEMS = 2
#: Seconds :meth:`Helper.close` waits for the replies of work the helper still
#: has (done here meanwhile) before it stops the helper instead of keeping it:
#: a new helper costs about a second.
CLOSE_WAIT = 0.25


class HelperError(RuntimeError):
    """The helper process failed: its error, or that it died."""


class _Deferred:
    """Work for this process, done when its result is first asked for."""

    def __init__(self, fn, args):
        self._fn, self._args = fn, args

    def result(self, steal=False):
        if self._fn is not None:
            self._value = self._fn(*self._args)
            self._fn = self._args = None
        return self._value


class _Pending:
    """A request sent to the helper; :meth:`result` waits for its reply, or does the work here."""

    def __init__(self, helper, fn, args):
        self._helper = helper
        self._fn, self._args = fn, args
        self.done = False
        self._value = None
        self._error = None

    def result(self, steal=False):
        """The value (or the exception) of the request.

        ``steal``: when the helper has not started it yet (an earlier
        request is still at work), compute it here instead of waiting; the
        helper's reply, when it comes, is dropped.
        """
        if not self.done and steal:
            self._helper._read_ready_replies()
            if not self.done and not self._helper._started(self):
                self._value, self.done = self._fn(*self._args), True
        while not self.done:
            self._helper._read_reply()
        if self._error is not None:
            raise self._error
        return self._value


class Helper:
    """Runs functions here or in a helper process, and shares lists of work between the two.

    Requests run in the helper in the order they are submitted and their
    replies are read in that order; a thread writes them, so submitting
    never waits for the helper.

    Parameters
    ----------
    processes : int, optional
        1: everything runs in this process; 2: one helper process.  Default
        :func:`chrepair._threads.detect_processes`.

    Example
    -------
    >>> import math
    >>> with Helper(2) as helper:
    ...     later = helper.submit(math.hypot, 3.0, 4.0)
    ...     squares = helper.map(pow, [1, 2, 3, 4], 2)
    ...     later.result(), squares
    (5.0, [1, 4, 9, 16])
    """

    def __init__(self, processes=None):
        processes = detect_processes() if processes is None else int(processes)
        if processes not in (1, 2):
            raise ValueError(f"Helper: processes must be 1 or 2, got {processes}")
        self.processes = processes
        self._proc = None
        self._pending = collections.deque()
        self._outbox = None
        self._writer = None

    def __enter__(self):
        if self.processes == 2:
            self._proc = _IDLE.take() or _spawn()
            self._outbox = queue.Queue()
            self._writer = threading.Thread(target=self._write_all, daemon=True)
            self._writer.start()
        return self

    def __exit__(self, exc_type, exc, tb):
        # after an exception (Ctrl-C among them) a reply may have been read in part: not kept
        self.close(keep=exc_type is None)
        return False

    def close(self, keep=True):
        """Let the helper process go: kept idle for the next detection when all its work is done, else stopped.

        Work still pending is dropped (the process is killed: its replies
        are not wanted, and it may be busy for long).  ``keep=False``: stopped
        in any case.
        """
        _forget()  # this process's caches of the detection
        proc = self._proc
        if proc is None:
            return
        self._outbox.put(None)
        self._writer.join(timeout=5)
        if keep:
            try:
                self._read_replies_within(CLOSE_WAIT)
            except HelperError:
                pass
        if keep and not self._pending and proc.poll() is None and not self._writer.is_alive():
            # the last map's shared arguments and the caches would stay in the idle helper's memory
            try:
                self.submit(_forget).result()
                reusable = not self._pending
            except (HelperError, OSError):
                reusable = False
            self._proc = None
            if reusable and _IDLE.keep(proc):
                return
        self._proc = None
        _stop(proc, kill=bool(self._pending) or not keep)
        self._pending.clear()

    def submit(self, fn, *args):
        """``fn(*args)`` in the helper; ``.result()`` gives its value or raises its exception.

        ``fn`` must be a module-level function; its arguments and result
        pickle.  Without a helper it runs here when its result is asked for.
        """
        if self._proc is None:
            return _Deferred(fn, args)
        pending = _Pending(self, fn, args)
        self._pending.append(pending)
        payload = pickle.dumps((fn.__module__, fn.__qualname__, args), protocol=pickle.HIGHEST_PROTOCOL)
        if self._writer.is_alive():
            self._outbox.put(payload)
        else:  # closing: the writer has stopped, and the helper is idle
            _write_exact(self._proc.stdin, _HEADER.pack(len(payload)) + payload)
        return pending

    def map(self, fn, items, *args):
        """``[fn(x, *args) for x in items]``, the items shared between this process and the helper as each gets free.

        ``args`` go to the helper once; each item it takes is one request.
        The results are in the order of ``items``, whoever computed them.
        """
        items = list(items)
        if self._proc is None:
            return [fn(x, *args) for x in items]
        # its reply is not waited for: that would wait for all the helper had queued before it
        self.submit(_set_context, args)
        results = [None] * len(items)
        queued = collections.deque()
        taken = 0
        while taken < len(items):
            self._read_ready_replies()
            while queued and queued[0][1].done:
                k, pending = queued.popleft()
                results[k] = pending.result()
            while len(queued) < QUEUED_ITEMS and taken < len(items):
                queued.append((taken, self.submit(_in_context, fn, items[taken])))
                taken += 1
            if taken < len(items):
                results[taken] = fn(items[taken], *args)
                taken += 1
        # the last items: those the helper has not started are done here
        while queued:
            self._read_ready_replies()
            if queued[0][1].done or self._started(queued[0][1]):
                k, pending = queued.popleft()
            else:
                k, pending = queued.pop()
                if not pending.done:
                    pending._value, pending.done = fn(items[k], *args), True
            results[k] = pending.result()
        return results

    def _started(self, pending):
        """Whether the helper is at work on ``pending`` (every earlier request has replied)."""
        return bool(self._pending) and self._pending[0] is pending

    def _write_all(self):
        while True:
            payload = self._outbox.get()
            if payload is None:
                return
            try:
                _write_exact(self._proc.stdin, _HEADER.pack(len(payload)) + payload)
            except (BrokenPipeError, OSError, AttributeError):
                return  # the reader reports the helper's death

    def _read_replies_within(self, seconds):
        """Read replies as they arrive, for at most ``seconds``."""
        deadline = time.monotonic() + seconds
        while self._pending:
            left = deadline - time.monotonic()
            if left <= 0 or not select.select([self._proc.stdout], [], [], left)[0]:
                return
            self._read_reply()

    def _read_ready_replies(self):
        """Read the replies that have arrived, without waiting."""
        while self._pending and select.select([self._proc.stdout], [], [], 0)[0]:
            self._read_reply()

    def _read_reply(self):
        """Read the next reply (waiting for it) into the oldest pending request."""
        if not self._pending:
            raise HelperError("a reply was asked for a request the helper no longer has")
        pending = self._pending.popleft()
        head = _read_exact(self._proc.stdout, _HEADER.size)
        body = None if head is None else _read_exact(self._proc.stdout, _HEADER.unpack(head)[0])
        if body is None:
            raise HelperError(f"the detector's helper process died (exit status {self._proc.poll()})")
        status, value = pickle.loads(body)
        if pending.done:
            return  # done here meanwhile: the helper's copy is dropped
        if status == "ok":
            pending._value = value
        elif status == "raise":
            pending._error = value
        else:
            pending._error = HelperError(f"the detector's helper process failed: {value}")
        pending.done = True


def start_helper():
    """Start a helper process now, idle, for this process's next detection.

    Its start-up (about a second of imports) then runs beside whatever this
    process does meanwhile.  Nothing happens when a detection here uses one
    process (:func:`chrepair._threads.detect_processes`) or a helper is idle
    already.

    Example
    -------
    >>> start_helper()
    >>> with Helper(2) as helper:   # takes the started one
    ...     helper.submit(abs, -2).result()
    2
    >>> stop_helper()
    """
    if detect_processes() == 2:
        _IDLE.fill()


def stop_helper():
    """Stop the idle helper process, if there is one (the memory it holds is freed)."""
    _IDLE.stop()


def _spawn():
    # the helper imports this chrepair, wherever it was imported from
    root = str(Path(__file__).resolve().parents[2])
    env = os.environ | {"PYTHONPATH": os.pathsep.join([root] + [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p])}
    # unbuffered: a reply waiting in a read buffer would be invisible to select()
    # started in that folder: `-m` puts the current folder first on the path, and another checkout there would win
    proc = subprocess.Popen([sys.executable, "-m", "chrepair.symmetry._helper_process", str(os.getpid())],
                            stdin=subprocess.PIPE, stdout=subprocess.PIPE, bufsize=0, env=env, cwd=root)
    # the kernel kills the helper when the thread that started it ends (die_with_parent)
    proc.chrepair_owner = (os.getpid(), threading.current_thread())
    return proc


def _stop(proc, kill=False):
    if kill:
        proc.kill()
    try:
        proc.stdin.close()
    except OSError:
        pass
    try:
        proc.wait(timeout=5)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()
    proc.stdout.close()


class _IdleHelper:
    """The one idle helper process of this process, kept between detections.

    A helper is usable while the thread that started it lives (the kernel
    kills the helper when that thread ends, ``die_with_parent``), and only
    by the process that started it (not by a forked child).
    """

    def __init__(self):
        self._lock = threading.Lock()
        self._proc = None

    def take(self):
        """The idle helper, now the caller's, or None."""
        with self._lock:
            proc, self._proc = self._proc, None
        if proc is None:
            return None
        pid, thread = proc.chrepair_owner
        if pid != os.getpid() or not thread.is_alive() or proc.poll() is not None:
            _stop(proc, kill=True)
            return None
        return proc

    def keep(self, proc):
        """Keep ``proc`` as the idle helper; False when one is kept already (the caller stops ``proc``)."""
        with self._lock:
            if self._proc is not None:
                return False
            self._proc = proc
            return True

    def fill(self):
        proc = self.take() or _spawn()
        if not self.keep(proc):
            _stop(proc, kill=True)

    def stop(self):
        with self._lock:
            proc, self._proc = self._proc, None
        if proc is not None and proc.chrepair_owner[0] == os.getpid():
            # idle, nothing to finish: not waited for (it may still be loading, a second)
            _stop(proc, kill=True)

    def forget(self):
        """In a forked child: the parent's helper is not this process's."""
        proc, self._proc = self._proc, None
        self._lock = threading.Lock()
        if proc is not None:
            for stream in (proc.stdin, proc.stdout):
                try:
                    stream.close()  # this process's copies of the pipes only
                except OSError:
                    pass
            proc.returncode = 0  # not this process's child: never waited for here


_IDLE = _IdleHelper()
atexit.register(_IDLE.stop)
if hasattr(os, "register_at_fork"):
    os.register_at_fork(after_in_child=_IDLE.forget)


def _read_exact(stream, size):
    """``size`` bytes from a raw stream, or None at its end."""
    chunks, left = [], size
    while left:
        chunk = stream.read(left)
        if not chunk:
            return None
        chunks.append(chunk)
        left -= len(chunk)
    return b"".join(chunks)


def _write_exact(stream, data):
    view = memoryview(data)
    while view:
        view = view[stream.write(view):]


#: In the helper process: the shared arguments of the current :meth:`Helper.map`.
_CONTEXT = ()


def _set_context(args):
    global _CONTEXT
    _CONTEXT = args


def _in_context(fn, item):
    return fn(item, *_CONTEXT)


#: Functions that drop what a module keeps of one detection's work (:func:`forgotten_after_detection`).
_FORGETTERS = []


def forgotten_after_detection(clear):
    """Register ``clear()``, which drops a cache a module keeps of one detection's work.

    :meth:`Helper.close` calls every registered one in this process and in
    the helper it keeps, so neither holds a finished detection's arrays.
    """
    _FORGETTERS.append(clear)
    return clear


def _forget():
    _set_context(())
    for clear in _FORGETTERS:
        clear()
