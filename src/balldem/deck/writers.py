"""The deck's periodic outputs as writers on the model's triggers
(:mod:`balldem.model.triggers`): HISTORY REPEAT N, RECORD N and PLOT MEDIA N fire
at the multiples of N of the cycle counter (thesis 7.3.5: "the plot interval being
supplied to the program via a single PLOT request"), which RETURN sets back to
zero; a last writer checks, about every 0.25 s of wall-clock time, whether SIGINT
or SIGTERM asked the run to stop.  Writers only split the cycling into chunks,
which does not change the results."""

from __future__ import annotations

import time

from balldem.model.triggers import Periodic, Trigger


class InterruptRequested(BaseException):
    """Raised from inside cycling when SIGINT/SIGTERM asked the run to stop."""

    def __init__(self, signum):
        super().__init__(signum)
        self.signum = signum


class WallClockTrigger(Trigger):
    """Fires about every ``target`` seconds of wall-clock time: the interval in cycles
    doubles or halves to follow the speed of the run."""

    def __init__(self, cycles=200, target=(0.1, 0.5)):
        self.interval = cycles
        self.target = target
        self.next = None
        self.last = time.perf_counter()

    def next_after(self, cycle):
        if self.next is None or self.next <= cycle:
            self.next = cycle + self.interval
        return self.next

    def fired(self, cycle):
        now = time.perf_counter()
        if now - self.last < self.target[0]:
            self.interval = min(self.interval * 2, 1 << 20)
        elif now - self.last > self.target[1]:
            self.interval = max(self.interval // 2, 1)
        self.last = now
        self.next = cycle + self.interval

    def shift(self, delta):
        if self.next is not None:
            self.next += delta


class DeckOutputs:
    """Attaches the interpreter's periodic outputs to its model (in the order history,
    record, plot, then the interrupt check) whenever an interval or the model changes."""

    ORDER = ("history", "record", "plot")

    def __init__(self, interp):
        self.interp = interp
        self.model = None
        self.handles = []
        self.clock = WallClockTrigger()

    def attach(self, model):
        self.detach()
        self.model = model
        state = self.interp.state
        actions = {"history": self.interp.write_history, "record": self.interp.write_record,
                   "plot": self.interp.plot}
        for name in self.ORDER:
            n = getattr(state, f"{name}_interval")
            if n:
                self.handles.append(model.attach(_Call(actions[name]), Periodic(n, follows_reset=False)))
        self.handles.append(model.attach(self._check_interrupt, self.clock))

    def detach(self):
        if self.model is not None:
            for h in self.handles:
                self.model.detach(h)
        self.handles = []

    def _check_interrupt(self, model):
        self.clock.fired(model.cycles)
        if self.interp.interrupt is not None:
            raise InterruptRequested(self.interp.interrupt)


class _Call:
    """A writer that calls ``action()`` (the interpreter's outputs take no model)."""

    def __init__(self, action):
        self.action = action

    def __call__(self, model):
        self.action()
