"""``path_planner``'s waypoint bookkeeping (no ROS): which goal is next, retries, skips, pause.

The node sends ``current()`` to move_base, waits up to the waypoint timeout, and reports what
happened; the mission answers what to do next::

    >>> m = Mission(["a", "b"], retries=1)
    >>> m.report(reached=False)
    'retry'
    >>> m.report(reached=False), m.current(), m.skipped
    ('skip', 'b', [0])
"""


class Mission:
    def __init__(self, waypoints, retries=1):
        if retries < 0:
            raise ValueError(f"retries must be >= 0, got {retries}")
        self.waypoints = list(waypoints)
        self.retries = int(retries)
        self.index = 0
        self.attempts = 0
        self.skipped = []
        self.paused = False

    @property
    def finished(self) -> bool:
        return self.index >= len(self.waypoints)

    def current(self):
        return None if self.finished else self.waypoints[self.index]

    def report(self, reached: bool) -> str:
        """The outcome of the current goal -> 'next', 'retry' (after clearing costmaps), 'skip'
        or 'done'."""
        if self.finished:
            return "done"
        if reached:
            self._advance()
            return "done" if self.finished else "next"
        self.attempts += 1
        if self.attempts <= self.retries:
            return "retry"
        self.skipped.append(self.index)
        self._advance()
        return "skip"

    def _advance(self):
        self.index += 1
        self.attempts = 0

    def pause(self):
        """Stop after the current goal is cancelled; the current goal is kept for resume."""
        self.paused = True
        self.attempts = 0

    def resume(self):
        self.paused = False

    def progress(self) -> float:
        return self.index / len(self.waypoints) if self.waypoints else 1.0
