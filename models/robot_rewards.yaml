# R(a, s'): what the robot earns for taking action a and the task reaching s'. Shared by the
# proactive and the reactive robot (paper §3.2); unlisted pairs earn 0.
description: Robot reward table (cobot_drake.collab.robot_models.load_rewards).
rewards:
  GlobalSuccess:
    idle: [6.0, "the product was inspected: the point of the whole task"]
    graspPlanning: [6.0, "success while the robot only prepared"]
    point: [6.0, "success after a reminder"]
    grasp: [6.0, "success by the robot's take-over"]
    cancel: [3.0, "success reached while backing off earns less: the robot got in the way"]
  GlobalFail:
    idle: [-3.0, "the product fell into the red container"]
    graspPlanning: [-3.0, "the product fell into the red container"]
    point: [-3.0, "the product fell into the red container"]
    grasp: [-3.0, "the product fell into the red container"]
    cancel: [-3.0, "the product fell into the red container"]
  WarningReceived:
    idle: [-3.0, "a warning ignored: intrusive and unsafe"]
    grasp: [-3.0, "a warning caused by, or ignored during, a take-over"]
  TaskHuman:
    grasp: [-1.0, "intervening on a human who is doing fine"]
    point: [-1.0, "reminding a human who is doing fine"]
    cancel: [-1.0, "cancelling for nothing wastes the robot's time"]
  HumanNeedsHelp:
    idle: [0.0, "the reactive robot is not punished for waiting one step"]
