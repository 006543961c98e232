# The human of the authors' logged runs: how she answered the robot (AUTHORS-LOGS §4, recomputed
# from the published logs of Görür et al., GPL-3.0; numbers cited, no file copied). Each number is
# [value, "reason"]. This calibrates the simulated human, never a robot.
kind: logged
description: Reactions of the human in the authors' logs (cobot_drake.collab.reactions.LoggedReactions).
# P(stop gesture | a take-over she can see), by when the take-over began (seconds into the task)
warn_by_time:
  0s: [0.92, "AUTHORS-LOGS §4, reactive grasps at 10-15 s: 11/12 refused (none came earlier)"]
  15s: [0.57, "AUTHORS-LOGS §4, 15-20 s: 20/35"]
  20s: [0.35, "AUTHORS-LOGS §4, 20-25 s: 18/51"]
  25s: [0.13, "AUTHORS-LOGS §4, 25-30 s: 4/30: a late take-over is accepted"]
  30s: [0.27, "AUTHORS-LOGS §4, >= 30 s: 3/11"]
# her state at the take-over scales that probability (refusal rate of the state / the overall 56/139)
state_factor:
  FailedToGrasp: [1.0, "AUTHORS-LOGS §4: 24/40, but 11/12 before 15 s: her failed lifts are the early take-overs the time bins already describe"]
  Evaluating: [0.9, "AUTHORS-LOGS §4: 21/59 = 36 %"]
  WarningTheRobot: [1.3, "AUTHORS-LOGS §4: a re-grasp while she is warning, 9/17 = 53 %"]
  Tired: [0.0, "AUTHORS-LOGS §4: 0/10 refused when tired"]
  NoAttention: [0.4, "AUTHORS-LOGS §4: NoAttention, RobotIsWarned or Recovery 2/13 = 15 %"]
  RobotIsWarned: [0.4, "AUTHORS-LOGS §4: with NoAttention and Recovery, 2/13"]
  Recovery: [0.4, "AUTHORS-LOGS §4: with NoAttention and RobotIsWarned, 2/13"]
trust_probability: [1.0, "AUTHORS-LOGS §1: trust was logged YES in every robot task"]
distrust_factor: [1.0, "AUTHORS-LOGS §4: trust had no visible effect (R1 with trust NO 11/30 refused, R2-R5 45/109)"]
gives_up_after_warning: [0.6, "AUTHORS-LOGS §6: after a refusal she tried again in 2 of 47 tasks (§4: 1 of 53), and no warned task was won by her (0/51); most refusals leave her too little time for another attempt after her 9 s gesture, so 0.6 is what gives 2 of 47 in the calibration (fitted to that row)"]
answers_while_warning:
  value: true
  why: "AUTHORS-LOGS §4: a re-grasp while she was warning was refused 9/17; after a warning (RobotIsWarned) 2/13 with NoAttention and Recovery"
goes_on_after_accepting:
  value: true
  why: "AUTHORS-LOGS §4: she never entered TaskRobot in any run; after a take-over she did not warn, made no further attempt (0 after 56 proactive grasps, 5 after 139 reactive) and her own steps went on, so a tired worker walked away while the robot finished (§6: 9 walks in 200 reactive tasks, 8 of them after 15 s)"
warning_delay_s: {median: 5.0, iqr: [4.3, 5.5], why: "AUTHORS-LOGS §4: the gesture starts about 5.0 s [4.3-5.5] after the robot's grasp decision; until then she keeps watching the arm"}
warning_lead_in: [0.213, "AUTHORS-LOGS §6: in 10 of 47 refusals the first row after the grasp was idle or lookAround, lasting about 6 s (a look at the product), before the stop gesture"]
