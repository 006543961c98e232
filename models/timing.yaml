# Durations of actions and task rules in seconds (reference §4, §6; AUTHORS-LOGS §3-§6).
# A step of hers is {median, iqr, why}: each step's length is drawn from the log-normal with that
# median whose quartiles fit the logged inter-quartile range (sigma = ln(q3/q1) / 1.349); the
# scenario option step_lengths: fixed uses the medians. A fixed number is [value, "reason"].
description: The world's timing (cobot_drake.collab.timing).
# The human's steps last what the authors' logged steps lasted from one step to the next
# (AUTHORS-LOGS §3, medians and quartiles over all conditions): their human waited for the
# robot's answer between steps, so each step is longer than its MORSE animation.
human:
  grasp_success: {median: 4.8, iqr: [4.6, 5.1], why: "a successful grasp reached the container 4.8 s [4.6-5.1] after it started (n = 265)"}
  grasp_failed: {median: 7.6, iqr: [6.4, 8.4], why: "a failed attempt: 7.6 s [6.4-8.4] to her next step"}
  warnRobot: {median: 9.2, iqr: [6.9, 10.8], why: "the stop gesture (WarningTheRobot / warnRobot): 9.2 s [6.9-10.8]"}
  lookAround: {median: 6.8, iqr: [4.7, 9.1], why: "a look around (NoAttention / lookAround): 6.8 s [4.7-9.1]"}
  idle: {median: 6.4, iqr: [4.5, 8.5], why: "a look at the product while evaluating (Evaluating / idle): 6.4 s [4.5-8.5]"}
  walkAway: {median: 11.9, iqr: [7.5, 15.9], why: "walking away (Tired / walkAway): 11.9 s [7.5-15.9]; she stays away for the rest of the task"}
human_by_state:  # where her state changes how long a step lasts
  TaskHuman:
    idle: {median: 4.1, iqr: [3.1, 5.6], why: "the first look at a new product (TaskHuman / idle): 4.1 s [3.1-5.6]"}
  Evaluating:
    lookAround: {median: 7.1, iqr: [4.9, 9.5], why: "a look around while evaluating (Evaluating / lookAround): 7.1 s; no range logged, so the relative spread of the same action in NoAttention (4.7-9.1 around 6.8)"}
  FailedToGrasp:
    idle: {median: 7.1, iqr: [5.6, 10.1], why: "a pause after a failed lift (FailedToGrasp / idle): 7.1 s [5.6-10.1]"}
robot:
  planning: [3.0, "planning a grasp takes 3 s and is skipped when already planned"]
  grasp_motion: [11.8, "the grasp-and-place animation lasts about 11.8 s"]
  release_after: [7.6, "the product is released into the green container 7.6 s into the motion"]
  lift_after: [4.0, "from 4 s into the motion the product is in the gripper, off the belt"]
  point: [3.0, "pointing at the product takes about 3 s"]
  cancel: [2.0, "cancelling waits 2 s, then the arm is reset"]
task:
  t_max: [30.0, "each task's time limit: then the belt runs on (reference §6)"]
  drop_after: [2.4, "the product reaches the red container about 2.4 s after the belt restarts (FAILs logged at 32.2-32.6 s)"]
  har_window: [1.0, "the recognizer needs one second of joints before it labels a gesture"]
  perception_delay: [2.7, "the robot decided a median 2.3-3.1 s after her step began (AUTHORS-LOGS §5: perception, the ROS round trip and a 1 s planning budget), and its action started then: the middle of that range; the same for every robot"]
  first_step_after: [0.9, "her first step of a task began 0.9 s after the task started (AUTHORS-LOGS §3)"]
