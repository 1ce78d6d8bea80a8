"""The detector's helper process: ``python -m chrepair.symmetry._helper_process PARENT_PID``.

Reads requests ``(module, function, args)`` from standard input (an 8-byte
length, then the pickle), runs them in order and writes ``("ok", result)``
, ``("raise", exception)`` or ``("error", message)`` (an
exception that does not pickle) to standard output the same way; exits at the end
of its input.  Started by :class:`chrepair.symmetry.helper.Helper`.
"""
import importlib
import os
import pickle
import signal
import sys
import traceback

from .._process import die_with_parent
from .._threads import configure_process
from .helper import _HEADER, _read_exact


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    die_with_parent(int(argv[0]))
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the detecting process decides what an interrupt does
    configure_process()
    _load_detector()
    source, sink = sys.stdin.buffer, sys.stdout.buffer
    while True:
        head = _read_exact(source, _HEADER.size)
        body = None if head is None else _read_exact(source, _HEADER.unpack(head)[0])
        if body is None:
            # every reply is written and flushed: the interpreter's teardown (0.3-0.4 s with
            # scipy loaded) would only keep the detecting process waiting in Helper.close
            os._exit(0)
        trace = ""
        try:
            module, name, args = pickle.loads(body)
            fn = importlib.import_module(module)
            for part in name.split("."):
                fn = getattr(fn, part)
            reply = ("ok", fn(*args))
        except Exception as exc:  # the detecting process raises it
            reply, trace = ("raise", exc), traceback.format_exc()
        try:
            payload = pickle.dumps(reply, protocol=pickle.HIGHEST_PROTOCOL)
        except Exception as exc:  # a result or an exception that does not pickle: what it was, as text
            what = f"{type(reply[1]).__name__}: {reply[1]}\n{trace}" if reply[0] == "raise" else f"its result does not pickle ({exc})"
            payload = pickle.dumps(("error", what), protocol=pickle.HIGHEST_PROTOCOL)
        sink.write(_HEADER.pack(len(payload)))
        sink.write(payload)
        sink.flush()


def _load_detector():
    """Import the detector before the first request.

    Every detection's requests need its modules (about half a second): loaded
    now, they are ready when the helper was started ahead of its detection
    (:func:`.helper.start_helper`), and otherwise loaded as early as the
    first request would load them.
    """
    from . import detector  # noqa: F401  (the modules of every request)


if __name__ == "__main__":
    sys.exit(main())
