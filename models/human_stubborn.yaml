# A human type: an MDP over the human states and actions (cobot_drake.collab.human_types).
# Every number is [value, "reason"]. 'rewards' are paid on reaching a state from another one;
# 'action_costs' on every use of the action. Rows map next states to probabilities; 'rest' spreads
# what is left over the unlisted states; '*' is the row for actions not listed.
# GlobalSuccess/GlobalFail are absorbing; only graspAttempt may lead to GlobalSuccess in the
# planning model (the simulator takes the real outcome from the grasp physics and the trays).
type: stubborn
description: Fails to lift more often and keeps retrying rather than accept help (paper §3.3, type ii).
colour: [0.95, 0.55, 0.1]  # orange: the marker of this type in the Meshcat view
discount: [0.95, "a task lasts a handful of steps; the human plans over about 20"]
policy:
  kind: softmax
  temperature: [0.4, "mostly the best action, sometimes another: people are not optimal"]
grasp_failure_scale: [1.0, "her lifts fail as anyone's do: the authors' grasp outcome depends on the task index only (AUTHORS-LOGS §3: success per attempt 17/27, 14/28, 10/26, 5/17 over all types)"]
rewards:
  GlobalSuccess: [10.0, "the task done is what every type works for"]
  TaskRobot: [-2.0, "a stubborn worker does not want the robot to take over"]
action_costs:
  lookAround: [-0.5, "a normal worker keeps looking at the product"]
  walkAway: [-3.0, "leaving the line is not what a fresh worker does"]
  warnRobot: [-5.0, "nobody gestures stop unprompted; warnings come from the reaction rules"]
  idle: [0.55, "she thinks it over and over: the authors' thinker idled 72 % of her Evaluating steps and spent 18.7 s per task evaluating (AUTHORS-LOGS §3, REFERENCE §4); P(idle | Evaluating) = 0.71"]
  graspAttempt: [0.5, "trying again is what a stubborn worker likes"]
transitions:
  TaskHuman:
    "*": {Evaluating: [0.95, "a new product is looked at first"], NoAttention: [0.05, "or her eyes are elsewhere: TaskHuman / idle led to Evaluating about 95 % of the time, else to NoAttention (AUTHORS-LOGS §4)"]}
  Evaluating:
    graspAttempt: {GlobalSuccess: [0.85, "she expects to lift it"], FailedToGrasp: [0.15, "products are sometimes heavy"]}
    lookAround: {NoAttention: [0.5, "looking away loses the product"], Evaluating: [0.5, "a glance only"]}
    idle: {Evaluating: [1.0, "still thinking: idling leaves her evaluating (AUTHORS-LOGS §4: her own action decides her next state; no Tired or NoAttention time in tasks 1-20, §3)"]}
    walkAway: {Recovery: [1.0, "leaving means a break"]}
    warnRobot: {RobotIsWarned: [1.0, "a warning is always noticed"]}
  FailedToGrasp:
    graspAttempt: {GlobalSuccess: [0.6, "she believes the next try works"], FailedToGrasp: [0.4, "often it does not"]}
    walkAway: {Recovery: [1.0, "leaving means a break"]}
    "*": {Evaluating: [1.0, "after a failed lift she looks at the product again (AUTHORS-LOGS §4: FailedToGrasp / idle → Evaluating)"]}
  NoAttention:
    lookAround: {NoAttention: [0.5, "keeps looking around"], Evaluating: [0.5, "back to the product"]}
    graspAttempt: {GlobalSuccess: [0.6, "grasping without looking is risky"], FailedToGrasp: [0.4, "misses it"]}
    walkAway: {Recovery: [1.0, "leaving means a break"]}
    "*": {Evaluating: [0.8, "attention returns"], NoAttention: [0.2, "still away in thought"]}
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
