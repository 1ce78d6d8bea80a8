"""Where the command line's messages go: the terminal, a log file, JSON lines.

On a terminal, a batch and the stages of one repair show a progress bar
(tqdm, on standard error); elsewhere (a pipe, a CI log) each step is one
plain line.  ``-q`` keeps only errors, ``-v`` adds details, ``--log-file``
copies every line with a time stamp, and ``--jsonl`` writes one JSON object
per event on standard output for scripts (the human lines stay on standard
error).
"""
import json
import logging
import sys
import time

LOGGER = "chrepair"


class _BarAwareHandler(logging.StreamHandler):
    """Writes lines above a progress bar instead of through it."""

    def __init__(self, console):
        super().__init__(console.stream)
        self.console = console

    def emit(self, record):
        if self.console.active_bar is None:
            return super().emit(record)
        self.console.active_bar.write(self.format(record), file=self.console.stream)


class Console:
    """The messages of one command.

    Parameters
    ----------
    quiet, verbose : bool
        Only errors; or details too.
    log_file : str, optional
        Also write every message (details included) with a time stamp here.
    jsonl : bool
        Events as JSON lines on standard output.
    stream : file, optional
        The terminal stream (standard error).

    Example
    -------
    >>> import io
    >>> c = Console(stream=io.StringIO())
    >>> c.info("merge done")
    >>> c.stream.getvalue()
    'merge done\\n'
    """

    def __init__(self, quiet=False, verbose=False, log_file=None, jsonl=False, stream=None):
        self.stream = stream or sys.stderr
        self.jsonl = jsonl
        self.quiet = quiet
        self.active_bar = None
        self.log = logging.getLogger(f"{LOGGER}.{id(self)}")
        self.log.propagate = False
        self.log.setLevel(logging.DEBUG)
        handler = _BarAwareHandler(self)
        handler.setLevel(logging.ERROR if quiet else logging.DEBUG if verbose else logging.INFO)
        handler.setFormatter(logging.Formatter("%(message)s"))
        self.log.addHandler(handler)
        self.handlers = [handler]
        if log_file:
            fh = logging.FileHandler(log_file, encoding="utf-8")
            fh.setLevel(logging.DEBUG)
            fh.setFormatter(logging.Formatter("%(asctime)s %(levelname)s %(message)s"))
            self.log.addHandler(fh)
            self.handlers.append(fh)

    @property
    def interactive(self):
        """Progress bars: a terminal, not quiet, no JSON lines."""
        return not self.quiet and not self.jsonl and hasattr(self.stream, "isatty") and self.stream.isatty()

    def debug(self, msg):
        self.log.debug(msg)

    def info(self, msg):
        self.log.info(msg)

    def warning(self, msg):
        self.log.warning(msg)

    def error(self, msg):
        self.log.error(msg)

    def event(self, event_name, /, **fields):
        """One JSON line ``{"event": event_name, "time": ..., **fields}`` on standard output (with ``--jsonl``)."""
        if self.jsonl:
            print(json.dumps({"event": event_name, "time": round(time.time(), 3)} | fields, default=str), flush=True)

    def bar(self, total, desc, unit):
        """A progress bar on a terminal; ``None`` elsewhere (plain lines are written instead)."""
        if not self.interactive:
            return None
        from tqdm import tqdm

        self.active_bar = tqdm(total=total, desc=desc, unit=unit, file=self.stream, dynamic_ncols=True, leave=True)
        return self.active_bar

    def end_bar(self):
        if self.active_bar is not None:
            self.active_bar.close()
            self.active_bar = None

    def close(self):
        self.end_bar()
        for h in self.handlers:
            self.log.removeHandler(h)
            h.close()
