"""Stand-ins the engine tests share."""


class Clock:
    """time.perf_counter and time.sleep: time passes only in sleep() (and where a test adds to
    ``now`` itself, a frame's cost say)."""

    def __init__(self, start=1000.0):
        self.now, self.slept = start, []

    def perf_counter(self):
        return self.now

    def sleep(self, s):
        assert s >= 0
        self.slept.append(s)
        self.now += s
