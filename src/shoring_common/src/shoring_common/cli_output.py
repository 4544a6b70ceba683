"""A command-line tool's result on standard output, whether or not anyone reads it."""

import os
import sys


def write_stdout(text):
    """Write ``text`` to standard output and flush it; False when standard output is closed.

    A reader that left (``tool ... | head``) is no fault of the tool: the rest is dropped
    quietly, standard output then goes to /dev/null so that the interpreter's last flush does
    not fail either. A standard output closed before the tool ran (``tool >&-``) loses the
    result: the caller says so and fails.
    """
    if sys.stdout is None:
        return False
    try:
        sys.stdout.write(text)
        sys.stdout.flush()
    except BrokenPipeError:
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
    except (OSError, ValueError):  # a closed descriptor or file object
        return False
    return True


def stdout_closed(prog):
    """The message for a result that could not be written, on standard error; exit status 2."""
    if sys.stderr is not None:
        print(f"{prog}: cannot write the result: standard output is closed", file=sys.stderr)
    return 2
