# How the simulated human answers the robot (paper §4.1); each number [value, "reason"].
description: Reaction rules of cobot_drake.collab.reactions.Reactions.
warn_when_not_needed: [0.9, "still grasping, evaluating or only briefly distracted: she nearly always stops the robot"]
approve_when_tired: [0.95, "the intervention is right when she is tired or walking away to recover (paper §4.1)"]
distraction_steps_for_full_approval: [4.0, "approval grows with time distracted; after ~4 steps (~15 s) she welcomes help"]
approve_after_failure: [0.8, "after failing to lift she is more likely to approve, unless still trying"]
trust_probability: [0.6667, "trust in the robot is drawn per scenario, yes with p = 2/3 (reference §4)"]
distrust_approval_scale: [0.5, "without trust every approval is half as likely"]
answers_while_warning:
  value: true
  why: "paper §4.1: she warns when the robot misjudges her need for help; her warning changes nothing in that need, so a take-over while she warns or has just warned is answered as any other (RobotIsWarned and WarningTheRobot are 'does not need help' in the rules); AUTHORS-LOGS §4: re-grasps while she warned were refused 9 of 17 times"
