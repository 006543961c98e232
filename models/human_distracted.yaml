# A human type: an MDP over the human states and actions (cobot_drake.collab.human_types).
# Every number is [value, "reason"]. 'rewards' are paid on reaching a state from another one;
# 'action_costs' on every use of the action. Rows map next states to probabilities; 'rest' spreads
# what is left over the unlisted states; '*' is the row for actions not listed.
# GlobalSuccess/GlobalFail are absorbing; only graspAttempt may lead to GlobalSuccess in the
# planning model (the simulator takes the real outcome from the grasp physics and the trays).
type: distracted
description: Looks around a lot and stalls in evaluating (paper §3.3, type iii).
colour: [0.6, 0.3, 0.8]  # purple: the marker of this type in the Meshcat view
ground_truth:  # how her steps read as the proactive robot's situations (cobot_drake.collab.ground_truth)
  long_evaluation: NoFocus
  why: "a distracted worker who stalls in evaluating has lost focus even before she looks around"
discount: [0.95, "a task lasts a handful of steps; the human plans over about 20"]
policy:
  kind: softmax
  temperature: [0.4, "mostly the best action, sometimes another: people are not optimal"]
rewards:
  NoAttention: [1.5, "a distracted person is rewarded in no attention (paper §3.3)"]
  GlobalSuccess: [10.0, "the task done is what every type works for"]
  TaskRobot: [2.0, "the robot finishing is acceptable but less satisfying than doing it"]
action_costs:
  lookAround: [0.0, "looking around costs this worker nothing"]
  walkAway: [-3.0, "leaving the line is not what a fresh worker does"]
  warnRobot: [-5.0, "nobody gestures stop unprompted; warnings come from the reaction rules"]
  idle: [-0.3, "waiting costs time against t_max"]
transitions:
  TaskHuman:
    "*": {Evaluating: [0.95, "a new product is looked at first"], NoAttention: [0.05, "or her eyes are elsewhere: TaskHuman / idle led to Evaluating about 95 % of the time, else to NoAttention (AUTHORS-LOGS §4)"]}
  Evaluating:
    graspAttempt: {GlobalSuccess: [0.85, "she expects to lift it"], FailedToGrasp: [0.15, "products are sometimes heavy"]}
    lookAround: {NoAttention: [0.8, "looking away loses the product"], Evaluating: [0.2, "sometimes only a glance"]}
    idle: {Evaluating: [0.6, "stalls in thought"], NoAttention: [0.35, "mind wanders"], Tired: [0.05, "rarely tired"]}
    walkAway: {Recovery: [1.0, "leaving means a break"]}
    warnRobot: {RobotIsWarned: [1.0, "a warning is always noticed"]}
  FailedToGrasp:
    graspAttempt: {GlobalSuccess: [0.7, "a second try usually works"], FailedToGrasp: [0.3, "or fails again"]}
    walkAway: {Recovery: [1.0, "leaving means a break"]}
    "*": {Evaluating: [0.7, "rethinks the grasp"], Tired: [0.2, "effort tires"], NoAttention: [0.1, "gives up looking"]}
  NoAttention:
    lookAround: {NoAttention: [0.75, "keeps looking around"], Evaluating: [0.25, "back to the product"]}
    graspAttempt: {GlobalSuccess: [0.6, "grasping without looking is risky"], FailedToGrasp: [0.4, "misses it"]}
    walkAway: {Recovery: [1.0, "leaving means a break"]}
    "*": {Evaluating: [0.5, "attention returns"], NoAttention: [0.5, "still away in thought"]}
  Tired:
    graspAttempt: {GlobalSuccess: [0.5, "tired arms still lift sometimes"], FailedToGrasp: [0.5, "or do not"]}
    walkAway: {Recovery: [1.0, "leaving to recover"]}
    "*": {Evaluating: [0.6, "a normal worker shakes it off"], Tired: [0.4, "or stays tired"]}
  Recovery:
    "*": {Recovery: [1.0, "away for the rest of the task"]}
  WarningTheRobot:
    "*": {RobotIsWarned: [1.0, "the stop gesture reaches the robot"]}
  RobotIsWarned:
    "*": {Evaluating: [1.0, "back to the product after the warning"]}
  TaskRobot:
    "*": {TaskRobot: [1.0, "the robot has the task now"]}
