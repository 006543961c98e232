# The reactive robot (paper §3.2): an MDP whose state is observed through fixed rules
# (cobot_drake.collab.robots.ReactiveRobot). Every number is [value, "reason"].
name: reactive
description: Reactive MDP; takes over when the rules say the human needs help.
discount: [0.95, "a task lasts a handful of steps"]
help_timeout_s: [15.0, "rule (i): 15 s without success leaves the robot time to finish before t_max (30 s)"]
transitions:
  TaskHuman:
    idle: {TaskHuman: [0.6, "most steps the human just carries on"], GlobalSuccess: [0.3, "and often finishes"], HumanNeedsHelp: [0.1, "sometimes gets stuck"]}
    grasp: {WarningReceived: [0.6, "taking over from a busy human draws a warning"], TaskRobot: [0.3, "or she lets it"], TaskHuman: [0.1, "or nothing happens yet"]}
    cancel: {TaskHuman: [0.7, "nothing to cancel"], GlobalSuccess: [0.3, "she carries on and finishes"]}
  HumanNeedsHelp:
    idle: {HumanNeedsHelp: [0.6, "stuck humans stay stuck"], GlobalFail: [0.3, "time runs out"], GlobalSuccess: [0.1, "or she manages"]}
    grasp: {TaskRobot: [0.8, "the robot takes over"], WarningReceived: [0.15, "unless she objects"], GlobalFail: [0.05, "or it is too late"]}
    cancel: {HumanNeedsHelp: [0.7, "nothing to cancel"], GlobalFail: [0.3, "time runs out"]}
  WarningReceived:
    cancel: {TaskHuman: [0.8, "backing off hands the task back"], GlobalSuccess: [0.15, "she finishes"], GlobalFail: [0.05, "or not in time"]}
    "*": {WarningReceived: [0.8, "she keeps warning while the robot does not back off"], GlobalFail: [0.2, "time runs out"]}
  TaskRobot:
    grasp: {GlobalSuccess: [0.85, "the take-over places the product"], WarningReceived: [0.1, "she changes her mind"], GlobalFail: [0.05, "a miss"]}
    "*": {TaskRobot: [0.6, "the task waits for the robot"], GlobalFail: [0.4, "and fails if it does nothing"]}
