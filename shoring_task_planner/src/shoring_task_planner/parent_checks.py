"""A verifier whose checks in ``pid``'s forked workers are answered by the parent process.

A verifier that talks to a server through a client of the parent (the planner node's one
GeometricCheck action client) cannot be used in a forked process: the client's connections
and threads stay with the parent. :class:`ParentAnsweredVerifier` wraps such a verifier. In
the parent it asks it directly; parallel deepening opens one pipe per worker
(:meth:`ParentAnsweredVerifier.open_channel`) before forking it, and the worker's copy sends
each query (the state's table and the action) through its pipe and waits for the verdict. A
thread of the parent answers the pipes one query at a time through the wrapped verifier, so
the checks stay sequential, as on the robot (thesis 6.1 checks one action at a time).

A worker that is stopped (its subtrees come after the answer) has its channel closed first:
its pending query is not asked, or, when it is being asked, its answer is dropped. A worker
whose parent died sees its pipe closed and exits. A fault of the wrapped verifier (any
exception) is sent to the worker, which raises :class:`ParentCheckError` with its text, and is
kept as :attr:`ParentAnsweredVerifier.fault` so that the caller can report the original.
ROS-free.
"""

import logging
import multiprocessing
import multiprocessing.connection
import os
import threading

from .strips import State

LOG = logging.getLogger(__name__)
POLL_S = 0.2  # how often the answering thread looks for new channels and for close()


class ParentCheckError(RuntimeError):
    """The parent could not answer a worker's query: the wrapped verifier raised."""


class ParentAnsweredVerifier:
    """Callable (state, action) -> Verdict; ``verifier`` is asked in the parent process only.

    ``domain``: the domain of the states asked about (a worker sends only a state's table).
    """

    def __init__(self, verifier, domain):
        self.verifier = verifier
        self.domain = domain
        self.fault = None  # the first exception of ``verifier`` while answering a worker
        self.answered = 0  # queries of workers answered
        self.dropped = 0  # queries of stopped workers not answered
        self._owner = os.getpid()
        self._ask_lock = threading.Lock()  # one check at a time: the parent's and the thread's
        self._lock = threading.Lock()  # guards _channels, _thread, _reading and _unread
        self._reading = None  # the parent end the answering thread is reading from
        self._unread = False  # _reading was closed meanwhile: the thread closes it after recv
        self._channels = []  # parent ends of the open channels
        self._thread = None
        self._stopping = False
        self._child_end = None  # in a worker: its end of its channel

    # -- in the worker ---------------------------------------------------------------------
    def attach(self, child_end):
        """In a freshly forked worker: talk to the parent through ``child_end``. The parent ends
        the worker inherited are closed, so that when the parent dies the pipe is closed."""
        for end in self._channels:
            end.close()
        self._channels = []
        self._thread = None
        self._child_end = child_end
        self._owner = os.getpid()

    def __call__(self, state, action):
        if self._child_end is None:
            with self._ask_lock:
                return self.verifier(state, action)
        table = state.table if isinstance(state, State) else state
        try:
            self._child_end.send((table, action))
            kind, value = self._child_end.recv()
        except (EOFError, OSError):
            # The parent is gone: nobody wants this search's result.
            raise SystemExit(3) from None
        if kind == "error":
            raise ParentCheckError(value)
        return value

    # -- in the parent ---------------------------------------------------------------------
    def open_channel(self):
        """A pipe for one worker about to be forked: (the worker's end, a key for
        close_channel). The parent keeps its end; the caller closes the worker's end in the
        parent once the worker is started."""
        if os.getpid() != self._owner or self._child_end is not None:
            raise RuntimeError("open_channel: only the process that made the verifier opens one")
        parent_end, child_end = multiprocessing.Pipe()
        with self._lock:
            self._channels.append(parent_end)
            if self._thread is None or not self._thread.is_alive():
                self._stopping = False
                self._thread = threading.Thread(
                    target=self._answer_loop, name="parent-checks", daemon=True
                )
                self._thread.start()
        return child_end, parent_end

    def close_channel(self, key):
        """Stop answering the channel ``key`` (its worker is stopped): a query it has pending is
        dropped; an answer being prepared for it is not sent."""
        with self._lock:
            if key in self._channels:
                self._channels.remove(key)
                self._close_end(key)

    def close(self):
        """Close every channel and end the answering thread."""
        with self._lock:
            channels, self._channels = self._channels, []
            self._stopping = True
            thread = self._thread
            for end in channels:
                self._close_end(end)
        if thread is not None and thread is not threading.current_thread():
            thread.join()

    def _close_end(self, end):
        # Under _lock. An end being read is closed by the answering thread once its recv()
        # returns: closed under it, recv() fails, and its descriptor, reused by the next
        # worker's pipe, could swallow that worker's query.
        if end is self._reading:
            self._unread = True
        else:
            end.close()

    def _open(self, end):
        with self._lock:
            return end in self._channels

    def _answer_loop(self):
        while True:
            with self._lock:
                if self._stopping:
                    return
                channels = list(self._channels)
            if not channels:
                multiprocessing.connection.wait([], POLL_S)
                continue
            try:
                ready = multiprocessing.connection.wait(channels, POLL_S)
            except (OSError, ValueError):  # a channel closed meanwhile
                continue
            for end in ready:
                try:
                    self._answer(end)
                except Exception:  # noqa: BLE001 - the thread must go on answering the others
                    LOG.exception("parent checks: answering a worker's query failed")
                    self.close_channel(end)  # its worker sees its pipe closed and exits

    def _answer(self, end):
        with self._lock:
            if end not in self._channels:
                return
            self._reading, self._unread = end, False
        query = None
        try:
            query = end.recv()
        except (EOFError, OSError):  # the worker is gone
            pass
        finally:
            with self._lock:
                closed, self._reading, self._unread = self._unread, None, False
                if closed:  # stopped while its query was read: closed now, the query dropped
                    self.dropped += query is not None
                    end.close()
        if closed:
            return
        if query is None:
            self.close_channel(end)
            return
        table, action = query
        if not self._open(end):  # stopped while the query was read
            self.dropped += 1
            return
        try:
            with self._ask_lock:
                reply = ("verdict", self.verifier(State(self.domain, table), action))
        except Exception as error:  # noqa: BLE001 - sent to the worker, kept for the caller
            if self.fault is None:
                self.fault = error
            reply = ("error", f"{type(error).__name__}: {error}")
        with self._lock:  # a worker stopped while its query was asked gets no answer
            if end not in self._channels:
                self.dropped += 1
                return
            try:
                end.send(reply)
            except OSError:
                self._channels.remove(end)
                end.close()
                return
        self.answered += 1
