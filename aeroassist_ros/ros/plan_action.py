# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The planning action ``plan_plane_change`` (``aeroassist_msgs/action/PlanPlaneChange``).

:class:`PlanActionServer` serves it on a :class:`~aeroassist_ros.ros.node.GraphNode` (the
``trajectory_planner`` node with ``mode: serve``): each goal is planned by the core's
:class:`~aeroassist_ros.core.planner.problems.plane_change.PlaneChangePlanner` exactly as
``aeroassist plan`` and the optimal scenarios do (the node's configuration, with the settings
the goal gives over it: :func:`~aeroassist_ros.ros.convert.plan_request_from_goal`), in a worker
thread, while the node's executor goes on serving cancel and result requests.

- **Feedback** once per IPOPT iteration (the core's ``on_iteration`` hook): the solve's index
  and name, the iteration, the objective and the constraint violation.
- **Cancel** is accepted at once; the hook then returns True, which stops IPOPT at its next
  iteration, and every later solve of the plan at its first, so the goal ends ``CANCELED``
  within an iteration or two (plus, at worst, the plan's re-integration when the cancel came
  during its last solve).
- **Result**: ``success`` and a message, the ``PlanSummary`` and the profile (the joints of
  ``guidance/profile``). A goal ends ``SUCCEEDED`` when IPOPT converged and the re-integrated
  plan respects its heating limits (the message says how it meets the target orbit);
  ``ABORTED`` otherwise, with
  the reason in ``message`` (a bad goal value, an unknown vehicle, an unreachable target, a
  plan missing its limits; the summary and profile are filled when there is a plan).
- One goal at a time: a goal sent while another is being planned is rejected (logged).
- A plan that succeeded is also handed to ``on_plan`` (the node publishes it on
  ``guidance/profile`` and ``guidance/path``, latched, as a run's plan is: RViz, Foxglove and a
  recorder see the last plan served without being action clients).

The built planners (CasADi and IPOPT objects, seconds to build) are kept for the last
``planners_kept`` settings, so goals that change only Delta i_f reuse them.
"""

from __future__ import annotations

from collections.abc import Callable
import threading
from typing import Any

from . import convert
from .contract import ACTIONS
from ..core.config.params import ConfigError

__all__ = ['PlanActionServer', 'ACTION_NAME']

#: The action's name (relative: under the node's namespace), from the contract.
ACTION_NAME = ACTIONS['plan_plane_change'].name


class PlanActionServer:
    """
    Serve ``plan_plane_change`` on a node.

    Parameters
    ----------
    graph_node
        The :class:`~aeroassist_ros.ros.node.GraphNode` whose executor serves the action (its
        main loop must keep spinning, e.g. :meth:`GraphNode.idle`).
    config
        The configured planner settings
        (:class:`~aeroassist_ros.core.planner.problems.plane_change.PlaneChangeConfig`), which
        a goal's 0 or "" keeps.
    vehicle, atmosphere
        The configured vehicle (a goal's ``vehicle: ""``) and the atmosphere planned through.
    planners_kept
        Built planners kept for reuse (the last settings used).
    on_plan
        Called in the node's executor thread with each plan whose goal succeeded (a
        :class:`~aeroassist_ros.core.planner.problems.plane_change.PlaneChangeResult`), after
        the goal's result is set; None: nothing.

    """

    def __init__(self, graph_node: Any, config: Any, vehicle: Any, atmosphere: Any,
                 planners_kept: int = 2,
                 on_plan: Callable[[Any], None] | None = None) -> None:
        from aeroassist_msgs.action import PlanPlaneChange
        from rclpy.action import ActionServer

        self.graph_node = graph_node
        self.config = config
        self.vehicle = vehicle
        self.atmosphere = atmosphere
        self.planners_kept = max(1, int(planners_kept))
        self.on_plan = on_plan
        self._planners: dict[tuple[Any, str], Any] = {}
        self._lock = threading.Lock()
        self._busy = False
        self._stopping = False
        self._worker: threading.Thread | None = None
        #: Goals by outcome (``accepted``, ``rejected``, ``succeeded``, ``aborted``,
        #: ``canceled``), for the node's status.
        self.counts = dict.fromkeys(('accepted', 'rejected', 'succeeded', 'aborted',
                                     'canceled'), 0)
        self.last_message = ''
        self._server = ActionServer(graph_node.node, PlanPlaneChange, ACTION_NAME,
                                    execute_callback=self._execute,
                                    goal_callback=self._on_goal,
                                    cancel_callback=self._on_cancel)

    @property
    def busy(self) -> bool:
        """Tell whether a goal is being planned."""
        return self._busy

    # -- the action server's callbacks (the node's executor thread) ---------------------------

    def _on_goal(self, goal: Any) -> Any:
        from rclpy.action import GoalResponse
        with self._lock:
            if self._busy or self._stopping:
                self.counts['rejected'] += 1
                why = 'the node is stopping' if self._stopping else 'a plan is being computed'
                self.graph_node.log.warning(f'{ACTION_NAME}: goal rejected: {why} (one goal '
                                            'at a time)')
                return GoalResponse.REJECT
            self._busy = True
            self.counts['accepted'] += 1
        return GoalResponse.ACCEPT

    def _on_cancel(self, goal_handle: Any) -> Any:
        from rclpy.action import CancelResponse
        self.graph_node.log.info(f'{ACTION_NAME}: cancel requested; IPOPT stops at its next '
                                 'iteration')
        return CancelResponse.ACCEPT

    async def _execute(self, goal_handle: Any) -> Any:
        """Plan in a worker thread and wait for it (the executor serves cancels meanwhile)."""
        from rclpy.task import Future
        # Bound to the executor: its completion (in the worker) wakes the executor, which
        # resumes this coroutine.
        done: Any = Future(executor=self.graph_node.node.executor)
        self._worker = threading.Thread(target=self._work, args=(goal_handle, done),
                                        name=ACTION_NAME, daemon=True)
        self._worker.start()
        try:
            outcome, result, plan = await done
        finally:
            self._worker.join()
            self._worker = None
        try:
            if outcome == 'canceled' and not goal_handle.is_cancel_requested:
                outcome = 'aborted'  # stopped by the node's shutdown, not by the client
            {'succeeded': goal_handle.succeed, 'aborted': goal_handle.abort,
             'canceled': goal_handle.canceled}[outcome]()
            self.counts[outcome] += 1
            self.last_message = result.message
            text = f'{ACTION_NAME}: goal {outcome}: {result.message}'
            if outcome == 'succeeded':
                self.graph_node.log.info(text)
                if self.on_plan is not None and plan is not None:
                    self.on_plan(plan)
            else:
                self.graph_node.log.warning(text)
        finally:
            with self._lock:
                self._busy = False
        return result

    # -- the worker thread ------------------------------------------------------------------

    def _work(self, goal_handle: Any, done: Any) -> None:
        try:
            done.set_result(self._plan(goal_handle))
        except Exception as error:  # noqa: BLE001 - any failure becomes the goal's message
            done.set_result(('aborted', convert.plan_result(
                False, f'{type(error).__name__}: {error}'), None))

    def _stop_requested(self, goal_handle: Any) -> bool:
        return self._stopping or goal_handle.is_cancel_requested

    def _stop_reason(self) -> str:
        return 'the node is stopping' if self._stopping else 'canceled'

    def _plan(self, goal_handle: Any) -> tuple[str, Any, Any]:
        """Plan one goal: (outcome, ``PlanPlaneChange.Result``, the plan or None)."""
        from ..core.planner.solve import PlannerError
        try:
            request = convert.plan_request_from_goal(goal_handle.request)
            planner = self._planner(request)
        except (ValueError, ConfigError, OSError) as error:
            return 'aborted', convert.plan_result(False, f'bad goal: {error}'), None
        self.graph_node.log.info(
            f'{ACTION_NAME}: planning the plane change of {request.delta_i_deg:g} deg'
            + (f' with {request.changes}' if request.changes else '')
            + (f', vehicle {request.vehicle}' if request.vehicle else ''))
        on_iteration = self._reporter(goal_handle)
        try:
            plan = planner.solve(request.delta_i_deg, on_iteration=on_iteration)
        except PlannerError as error:
            if self._stop_requested(goal_handle):
                return 'canceled', convert.plan_result(
                    False, f'{self._stop_reason()}: IPOPT stopped ({error.status})'), None
            return 'aborted', convert.plan_result(False, str(error)), None
        if self._stop_requested(goal_handle):
            return 'canceled', convert.plan_result(
                False, f'{self._stop_reason()} (the plan was complete)'), None
        summary = plan.summary()
        success, message = _verdict(plan)
        outcome = 'succeeded' if success else 'aborted'
        return (outcome, convert.plan_result(success, message, summary, plan.profiles),
                plan if success else None)

    def _reporter(self, goal_handle: Any) -> Callable[[str, Any], bool]:
        """Make the ``on_iteration`` of a goal: feedback per iteration; True once a stop is due."""
        solves = [-1]

        def on_iteration(stage: str, report: Any) -> bool:
            if self._stop_requested(goal_handle):
                return True
            if report.iteration == 0:  # a solve starts at its starting point
                solves[0] += 1
            goal_handle.publish_feedback(convert.plan_feedback(
                max(solves[0], 0), stage, report.iteration, report.objective,
                report.constraint_violation))
            return False
        return on_iteration

    def _planner(self, request: Any) -> Any:
        """Return the planner of a request's settings and vehicle (built, or reused)."""
        from ..core.models.vehicle import load_vehicle
        from ..core.planner.problems.plane_change import PlaneChangePlanner
        config = self.config
        if request.changes:
            config = config.with_overrides(request.changes, source=f'goal of {ACTION_NAME}')
        key = (config, request.vehicle)
        planner = self._planners.pop(key, None)
        if planner is None:
            vehicle = load_vehicle(request.vehicle) if request.vehicle else self.vehicle
            planner = PlaneChangePlanner(config, vehicle, self.atmosphere)
        self._planners[key] = planner  # the most recent last
        while len(self._planners) > self.planners_kept:
            self._planners.pop(next(iter(self._planners)))
        return planner

    # -- the end ----------------------------------------------------------------------------

    def stop(self) -> None:
        """Refuse new goals and stop the running plan at its next IPOPT iteration."""
        with self._lock:
            self._stopping = True

    def destroy(self) -> None:
        """Destroy the action server."""
        self._server.destroy()


def _verdict(plan: Any) -> tuple[bool, str]:
    """
    (success, message) of a converged plan: success when it respects its heating limits.

    The message adds how the re-integrated plan (the independent propagator) meets the target
    orbit, and says so when it misses it (not a failure: the planner already refined the mesh
    ``mesh_refinements`` times).
    """
    head = (f'planned Delta i_f = {plan.delta_i_deg:g} deg: m_p/m_i = '
            f'{plan.propellant_fraction:.4f} (IPOPT {plan.solution.status})')
    check = plan.reintegration
    if check is None:
        return True, head
    orbit = (f'radius error {check.radius_error_m:.3g} m, inclination error '
             f'{check.inclination_error_deg:.3g} deg')
    target = (f're-integrated: in the target orbit ({orbit})' if check.lands_in_target else
              f're-integrated: misses the target orbit ({orbit})')
    if not check.limits_respected:
        return False, f'{head}; the re-integrated plan exceeds a heating limit; {target}'
    return True, f'{head}; {target}'
