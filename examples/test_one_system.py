"""Unit-test one LeafSystem on its own: FixValue on its inputs, AdvanceTo, Eval its outputs.

    python -m pytest examples/test_one_system.py

The TaskScheduler alone, without the plant or the human: given a product that reaches the
robot's green container, the task ends as the robot's success and the scheduler's monitor ends
the scenario once the last task has settled.
"""

import os

os.environ.setdefault("DRAKE_ALLOW_NETWORK", "meshcat")

from pydrake.systems.analysis import Simulator  # noqa: E402
from pydrake.systems.framework import EventStatus  # noqa: E402

from cobot_drake.collab.messages import ProductStatus  # noqa: E402
from cobot_drake.collab.timing import Timing
from cobot_drake.collab.task import TaskRules
from cobot_drake.systems.task_scheduler import TaskScheduler  # noqa: E402


def test_a_task_ends_when_the_product_reaches_a_green_container():
    scheduler = TaskScheduler(TaskRules(n_tasks=1, timing=Timing(t_max=30.0)), period=0.05)
    simulator = Simulator(scheduler)
    context = simulator.get_mutable_context()
    product = scheduler.GetInputPort("product_status")

    product.FixValue(context, ProductStatus())  # nothing on the belt yet
    simulator.AdvanceTo(0.2)
    info = scheduler.GetOutputPort("task_info").Eval(context)
    assert (info.index, info.running) == (1, True)

    product.FixValue(context, ProductStatus(1, "green_robot", "success", 0.25))  # the robot placed it
    simulator.AdvanceTo(0.4)
    info = scheduler.GetOutputPort("task_info").Eval(context)
    assert (info.outcome, info.who, info.done) == ("success", "robot", True)

    simulator.AdvanceTo(1.5)  # past the settle time after the last task
    assert scheduler.monitor(context).severity() == EventStatus.Severity.kReachedTermination
