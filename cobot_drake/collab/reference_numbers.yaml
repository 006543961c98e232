# The paper's and the authors' logs' numbers that our tables and the calibration stand beside ours
# (../shared/reference: the paper's Table 1, AUTHORS-LOGS.md). Data about their runs, never about
# our robots: nothing here is fitted to, only compared with. Every entry is [value, "where it is
# from"]; a share is [k, n]; a list of four is per block of ten tasks (1-10, 11-20, 21-30, 31-40).
description: Reference numbers (cobot_drake.collab.reference_numbers).

table1:  # by metric, then reference column, then condition
  success_rate:
    paper: {proactive: [0.87, "Table 1"], reactive: [0.73, "Table 1"]}
    authors' logs: {proactive: [0.865, "AUTHORS-LOGS §2: the published CSVs"], reactive: [0.730, "AUTHORS-LOGS §2"], human_alone: [0.575, "AUTHORS-LOGS §2: 52.5 % and 62.5 %"]}
    authors' logs, first attempts: {proactive: [0.843, "AUTHORS-LOGS §2: keeping each task's first completed attempt"], reactive: [0.766, "AUTHORS-LOGS §2"]}
  warnings_per_scenario:
    paper: {proactive: [1.6, "Table 1"], reactive: [13.8, "Table 1"]}
    authors' logs: {proactive: [1.6, "AUTHORS-LOGS §2: a hand-edited column"], reactive: [13.8, "AUTHORS-LOGS §2"]}
  mean_reward:
    paper: {proactive: [4.37, "Table 1"], reactive: [2.10, "Table 1"]}
    authors' logs: {proactive: [4.38, "AUTHORS-LOGS §2: recomputed by hand"], reactive: [2.10, "AUTHORS-LOGS §2"]}
  mean_task_duration_s:
    paper: {proactive: [21.40, "Table 1"], reactive: [24.77, "Table 1"]}
    authors' logs: {proactive: [21.41, "AUTHORS-LOGS §2"], reactive: [24.75, "AUTHORS-LOGS §2"]}
  estimation_accuracy:
    paper: {proactive: [0.7926, "Table 1: stage-1 estimation accuracy"]}
    authors' logs: {proactive: [0.790, "AUTHORS-LOGS §2: hand-corrected flags"], reactive: [0.784, "AUTHORS-LOGS §2: not reported in the paper"]}
  help_accepted:
    paper: {proactive: [0.7137, "Table 1: stage-2 estimation accuracy"], reactive: [0.4469, "Table 1"]}
    authors' logs: {proactive: [0.718, "AUTHORS-LOGS §2: take-overs not refused"], reactive: [0.447, "AUTHORS-LOGS §2"]}
  stage1_group_accuracy:
    authors' logs: {proactive: [0.389, "AUTHORS-LOGS §2: stage-1 states, hand-corrected, n = 175"]}

human_alone:  # AUTHORS-LOGS §3: 2 runs × 40 tasks, 20 per block
  success_by_block: [[[17, 20], [14, 20], [10, 20], [5, 20]], "AUTHORS-LOGS §3: success (n = 20 per bin)"]
  success_by_type:
    normal: [[29, 35], "AUTHORS-LOGS §3: their default mood, read as our normal worker"]
    stubborn: [[7, 20], "AUTHORS-LOGS §3: their thinker"]
    tired: [[8, 18], "AUTHORS-LOGS §3"]
    distracted: [[2, 7], "AUTHORS-LOGS §3 (marked † there: few tasks)"]
  success_per_attempt_by_block: [[[17, 27], [14, 28], [10, 26], [5, 17]], "AUTHORS-LOGS §3: success per own grasp attempt"]
  seconds_in_state_by_block:
    Evaluating: [[12.8, 11.9, 15.5, 13.0], "AUTHORS-LOGS §3: seconds per task in Evaluating"]
    FailedToGrasp: [[1.0, 2.9, 3.0, 2.6], "AUTHORS-LOGS §3"]
    NoAttention: [[0.0, 0.0, 0.7, 0.9], "AUTHORS-LOGS §3"]
    Tired: [[0.0, 0.0, 0.0, 4.7], "AUTHORS-LOGS §3"]
  attempts_per_task: [1.23, "AUTHORS-LOGS §3: attempts per task, alone"]
  # median, first and third quartile from one human step to the next (all conditions); null: no range logged
  step_durations:
    TaskHuman/idle: [[4.1, 3.1, 5.6], "AUTHORS-LOGS §3"]
    Evaluating/idle: [[6.4, 4.5, 8.5], "AUTHORS-LOGS §3"]
    "*/failed attempt": [[7.6, 6.4, 8.4], "AUTHORS-LOGS §3: a failed attempt"]
    FailedToGrasp/idle: [[7.1, 5.6, 10.1], "AUTHORS-LOGS §3"]
    Evaluating/lookAround: [[7.1, null, null], "AUTHORS-LOGS §3: no range logged"]
    NoAttention/lookAround: [[6.8, 4.7, 9.1], "AUTHORS-LOGS §3"]
    WarningTheRobot/warnRobot: [[9.2, 6.9, 10.8], "AUTHORS-LOGS §3: the stop gesture"]
    Tired/walkAway: [[11.9, 7.5, 15.9], "AUTHORS-LOGS §3 (n = 20)"]

answers:  # AUTHORS-LOGS §4: take-overs refused (stop gestures / grasps)
  refused_by_time:  # by the second the take-over began: [from, to)
    reactive: [{10-15: [11, 12], 15-20: [20, 35], 20-25: [18, 51], 25-30: [4, 30], 30-99: [3, 11]}, "AUTHORS-LOGS §4, R"]
    proactive: [{10-15: [1, 2], 15-20: [2, 11], 20-25: [2, 23], 25-30: [1, 17], 30-99: [0, 3]}, "AUTHORS-LOGS §4, P"]
  refused_by_state:  # her states at the take-over, joined by "/"
    reactive: [{FailedToGrasp: [24, 40], Evaluating: [21, 59], Tired: [0, 10], NoAttention/RobotIsWarned/Recovery: [2, 13]}, "AUTHORS-LOGS §4, R"]
    proactive: [{Evaluating: [6, 32], FailedToGrasp: [0, 14], Tired/NoAttention/Recovery: [0, 10]}, "AUTHORS-LOGS §4, P"]

reactive_runs:  # AUTHORS-LOGS §6: the human of the 5 reactive runs (200 tasks, 50 per block of ten)
  first_attempt_median_by_block: [[6.7, 8.8, 9.2, 10.3], "AUTHORS-LOGS §6: her first grasp attempt in a task, median s"]
  first_attempt_iqr: [[4.9, 12.0], "AUTHORS-LOGS §6: tasks 1-10, the only block whose spread is logged"]
  attempt_before_15s_by_block: [[[44, 50], [38, 50], [27, 50], [22, 50]], "AUTHORS-LOGS §6"]
  attempt_success_by_block: [[[47, 49], [29, 53], [13, 37], [6, 38]], "AUTHORS-LOGS §6: her attempts that succeeded, reactive runs (the alone runs: human_alone.success_per_attempt_by_block)"]
  in_flight_takeover_her_success: [[3, 27], "AUTHORS-LOGS §6: first take-overs decided during her grasp that ended in her success"]
  step_gap_by_block: [[[5.2, 4.3, 6.4], [5.9, 4.3, 7.8], [6.3, 4.8, 8.2], [6.0, 4.6, 8.1]], "AUTHORS-LOGS §6: median, q1, q3 of the gap to her next step"]
  step_gaps_per_block: [150, "about 50 tasks of 4 steps, each step but the last followed by another"]
  walked_away_tasks: [[9, 200], "AUTHORS-LOGS §6: Tired 8, Recovery 1"]
  walked_away_not_tired: [[0, 9], "AUTHORS-LOGS §6: walks begun in a state other than Tired or Recovery"]
  walked_away_before_15s: [[1, 9], "AUTHORS-LOGS §6: starting at 10.4-27.3 s"]
  tried_again_after_refusal: [[2, 47], "AUTHORS-LOGS §6"]
  gesture_delay_range: [[5.1, 5.8], "AUTHORS-LOGS §6: the stop gesture's first row after the grasp, s"]
  gesture_delay_tail: [9.5, "AUTHORS-LOGS §6: its tail, s"]
  lead_in_before_gesture: [[10, 47], "AUTHORS-LOGS §6: refusals whose first row after the grasp was idle or lookAround"]
  mood_mix:  # by block: [first task, last task]
    1-10: [{normal: [45, 50], stubborn: [5, 50]}, "AUTHORS-LOGS §6: the logs' moods mapped to ours"]
    31-40: [{stubborn: [23, 50], tired: [19, 50], distracted: [8, 50]}, "AUTHORS-LOGS §6"]
