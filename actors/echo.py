"""The echo actor: answers rpc/echo with what it was sent, counts clock ticks, and acknowledges
goals on task/status (proves request/reply, subscriptions and counters end to end)."""

from __future__ import annotations

from typing import Any, ClassVar

from actors.base import Actor
from actors.runner import main_for
from bus import keys as K
from bus.session import wall_stamp
from domain.messages import EchoReply, EchoRequest, Goal, TaskStatus, Tick


class EchoActor(Actor):
    """Serves `rpc/echo`; listens to `demo/clock` and `task/goal`."""

    DEFAULT_PARAMS: ClassVar[dict[str, Any]] = {"ack_goals": True}

    async def setup(self) -> None:
        self.served = 0
        self.ticks = 0
        self.last_tick_seq = 0
        self._status = self.publisher(K.TASK_STATUS)
        self.serve(K.RPC.format(service="echo"), EchoRequest, self._echo)
        self.subscribe(K.DEMO_CLOCK, Tick, self._on_tick, latest_only=True)
        self.subscribe(K.TASK_GOAL, Goal, self._on_goal)

    async def _echo(self, request: EchoRequest) -> EchoReply:
        self.served += 1
        return EchoReply(stamp=wall_stamp(), text=request.text, served=self.served, data=request.data)

    def _on_tick(self, tick: Tick) -> None:
        self.ticks += 1
        self.counters["ticks"] = self.ticks
        self.last_tick_seq = tick.seq

    def _on_goal(self, goal: Goal) -> None:
        self.log.info("goal_seen", goal_id=goal.goal_id, pddl=goal.pddl)
        if self.params["ack_goals"]:
            self._status.put(
                TaskStatus(
                    stamp=wall_stamp(),
                    goal_id=goal.goal_id,
                    state="received",
                    detail=f"echo saw goal {goal.pddl!r} (ticks so far: {self.ticks})",
                    reporter=self.name,
                )
            )


if __name__ == "__main__":
    main_for(EchoActor)
