# A human type: an MDP over the human states and actions (cobot_drake.collab.human_types).
# Every number is [value, "reason"]. 'rewards' are paid on reaching a state from another one;
# 'action_costs' on every use of the action. Rows map next states to probabilities; 'rest' spreads
# what is left over the unlisted states; '*' is the row for actions not listed.
# GlobalSuccess/GlobalFail are absorbing; only graspAttempt may lead to GlobalSuccess in the
# planning model (the simulator takes the real outcome from the grasp physics and the trays).
type: tired
description: Stalls in evaluating, gets exhausted and walks away to recover (paper §3.3, type iv).
colour: [0.2, 0.4, 0.9]  # blue: the marker of this type in the Meshcat view
ground_truth:  # how her steps read as the proactive robot's situations (cobot_drake.collab.ground_truth)
  evaluating: MayBeTired
  no_attention: MayBeTired
  why: "a tired worker who stalls or looks away is tired, whatever the counters say (reference §3: mood tired)"
discount: [0.95, "a task lasts a handful of steps; the human plans over about 20"]
policy:
  kind: softmax
  temperature: [0.4, "mostly the best action, sometimes another: people are not optimal"]
onset:
  Tired: [3, "exhaustion builds over a task: she becomes Tired no earlier than from her third step (after a first look and one more step), as the logged tired worker walked away (always from Tired) 10.4-27.3 s into a task, 1 of 9 walks before 15 s (AUTHORS-LOGS §6)"]
grasp_failure_scale: [1.0, "her lifts fail as anyone's do: the authors' grasp outcome depends on the task index only (AUTHORS-LOGS §3)"]
rewards:
  Tired: [0.5, "a tired person is rewarded for idling when tired (reference §4)"]
  Recovery: [6.2, "and for recovering: leaving to rest beats a doubtful lift once exhausted"]
  GlobalSuccess: [10.0, "the task done is what every type works for"]
  TaskRobot: [2.0, "the robot finishing is acceptable but less satisfying than doing it"]
action_costs:
  lookAround: [-0.5, "a normal worker keeps looking at the product"]
  walkAway: [-1.5, "leaving the line costs even a tired worker something: the logged one walked away in few tasks, only once tired (AUTHORS-LOGS §6)"]
  warnRobot: [-5.0, "nobody gestures stop unprompted; warnings come from the reaction rules"]
  idle: [0.1, "resting is what a tired worker wants: her first attempt came late in the shift, a median 9-10 s into the task (AUTHORS-LOGS §6)"]
  graspAttempt: [-3.0, "lifting is an effort when tired: the logged tired worker made 1.17 attempts a task and spent 13.7 s evaluating (AUTHORS-LOGS §3), and her first attempt came late in the shift (§6); P(graspAttempt | Evaluating) = 0.52"]
transitions:
  TaskHuman:
    "*": {Evaluating: [0.95, "a new product is looked at first"], NoAttention: [0.05, "or her eyes are elsewhere: TaskHuman / idle led to Evaluating about 95 % of the time, else to NoAttention (AUTHORS-LOGS §4)"]}
  Evaluating:
    graspAttempt: {GlobalSuccess: [0.85, "she expects to lift it"], FailedToGrasp: [0.15, "products are sometimes heavy"]}
    lookAround: {NoAttention: [0.5, "looking away loses the product"], Evaluating: [0.5, "a glance only"]}
    idle: {Evaluating: [0.45, "stalls in thought"], NoAttention: [0.05, "mind wanders"], Tired: [0.50, "once exhaustion can set in (onset), a further look often ends in it: with her walks from Tired this gives the logged 9 walks in 200 reactive tasks (AUTHORS-LOGS §6), and the tired type alone still succeeds in about 3 tasks of 10 (logged 8/18, §3)"]}
    walkAway: {Recovery: [1.0, "leaving means a break"]}
    warnRobot: {RobotIsWarned: [1.0, "a warning is always noticed"]}
  FailedToGrasp:
    graspAttempt: {GlobalSuccess: [0.7, "a second try usually works"], FailedToGrasp: [0.3, "or fails again"]}
    walkAway: {Recovery: [1.0, "leaving means a break"]}
    "*": {Evaluating: [0.4, "rethinks the grasp"], Tired: [0.55, "the effort exhausts"], NoAttention: [0.05, "gives up looking"]}
  NoAttention:
    lookAround: {NoAttention: [0.5, "keeps looking around"], Evaluating: [0.5, "back to the product"]}
    graspAttempt: {GlobalSuccess: [0.6, "grasping without looking is risky"], FailedToGrasp: [0.4, "misses it"]}
    walkAway: {Recovery: [1.0, "leaving means a break"]}
    "*": {Evaluating: [0.8, "attention returns"], NoAttention: [0.2, "still away in thought"]}
  Tired:
    graspAttempt: {GlobalSuccess: [0.5, "tired arms still lift sometimes"], FailedToGrasp: [0.5, "or do not"]}
    walkAway: {Recovery: [1.0, "leaving to recover"]}
    "*": {Evaluating: [0.2, "sometimes recovers on the spot"], Tired: [0.8, "stays exhausted"]}
  Recovery:
    "*": {Recovery: [1.0, "away for the rest of the task"]}
  WarningTheRobot:
    "*": {RobotIsWarned: [1.0, "the stop gesture reaches the robot"]}
  RobotIsWarned:
    "*": {Evaluating: [1.0, "back to the product after the warning"]}
  TaskRobot:
    "*": {TaskRobot: [1.0, "the robot has the task now"]}
