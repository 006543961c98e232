# The proactive robot (paper §3.2) whose time-dependent numbers come from the world's timing
# (cobot_drake.collab.timed_model): a POMDP with two stages of anticipation. Stage 1 guesses why
# the human is stalling (MayNotBeCapable, MayBeTired, NoFocus); stage 2 decides whether she needs
# help (NeedsHelp), a reminder (NeedsToBeReminded) or nothing (NoNeedHelp). Designed from the task
# alone, without data from the human simulator. Every number is [value, "reason"]; 'rest' spreads
# its mass over the unlisted outcomes; '*' is the row of every action not listed.
#
# This file holds only the numbers that are not about time: what her situations lead to in one
# step of hers, what each looks like to the robot, and how she answers its actions (the designed
# prior of the answers it learns). The builder reads models/timing.yaml and adds, each by its
# formula (timed_model.derive):
#   - the clock: the middle phase begins when a normal task is over (her first look and one lift
#     after her first step); the late phase begins at a decision after which her current step ends
#     past the last moment a planned take-over can still lift the product (t_max + drop - lift);
#   - the phase paces: P(a phase ends during one of her steps) = her step / the phase's length;
#   - the late hazard: P(the product falls before the robot's next decision, if she does not
#     finish and nobody takes over) = E[min(X, m)] / m for her evaluating step X of median m;
#   - the take-over's pace: P(a planned take-over places the product during one of her steps) =
#     her step / the release time.
# The arm keeps a grasp planned while it waits (planning leaves her as she was: the '*' row), so a
# take-over in the model is a planned one. The rows are those of models/proactive_robot.yaml (v2),
# each reason kept, with their late GlobalFail entry taken out and the rest scaled to sum to one:
# the product's fall is now the timing's hazard, the same for every situation.
name: proactive-timed
description: Proactive POMDP robot with two-stage anticipation, its clock derived from the world's timing.
discount: [0.95, "a task lasts a handful of steps; the horizon covers a whole task"]
transitions:  # per step of hers; in the late phase the builder adds the product's fall
  TaskHuman:
    "*@early": {TaskHuman: [0.6, "she is on it: a look, then a grasp"], GlobalSuccess: [0.2, "she places it"], MayNotBeCapable: [0.12, "her lift fails: lifts fail often, more so late in a shift"], NoFocus: [0.06, "she looks away"], MayBeTired: [0.02, "slow from the start"]}
    "*": {TaskHuman: [0.389, "still at it past the normal task time"], GlobalSuccess: [0.222, "she places it"], MayNotBeCapable: [0.167, "a failed lift or a stall after one"], MayBeTired: [0.111, "a stall: fatigue"], NoFocus: [0.111, "a stall: distraction"]}
    point: {TaskHuman: [0.6, "a needless reminder"], WarningReceived: [0.2, "annoys a busy human"], GlobalSuccess: [0.2, "she finishes anyway"]}
    grasp: {WarningReceived: [0.7, "taking over from a capable human draws a warning"], TaskRobot: [0.2, "or she lets it"], TaskHuman: [0.1, "or not yet"]}
  MayNotBeCapable:
    "*": {MayNotBeCapable: [0.444, "she tries again"], NeedsHelp: [0.222, "stops trying: she needs help"], GlobalSuccess: [0.278, "or the retry works"], NoNeedHelp: [0.056, "or she copes in her own way"]}
    point: {MayNotBeCapable: [0.631, "a reminder does not add strength"], WarningReceived: [0.211, "and irritates"], GlobalSuccess: [0.158, "she manages"]}
    grasp: {TaskRobot: [0.526, "she accepts help"], WarningReceived: [0.474, "or wants another try"]}
  MayBeTired:
    "*": {MayBeTired: [0.53, "fatigue persists"], NeedsHelp: [0.294, "exhaustion: she stops or leaves to rest"], GlobalSuccess: [0.176, "she pulls through"]}
    point: {MayBeTired: [0.706, "a reminder does not cure fatigue"], WarningReceived: [0.176, "and irritates"], GlobalSuccess: [0.118, "she pulls through"]}
    grasp: {TaskRobot: [0.684, "a tired human accepts help"], WarningReceived: [0.316, "unless she is not tired"]}
  NoFocus:
    "*": {NoFocus: [0.471, "still distracted"], NeedsToBeReminded: [0.294, "distracted long enough to need a reminder"], TaskHuman: [0.235, "attention returns"]}
    point: {NoNeedHelp: [0.579, "the reminder brings her back to the product: she needs nothing more"], NoFocus: [0.263, "a reminder before she is lost is often ignored"], WarningReceived: [0.158, "or annoys her"]}
    grasp: {WarningReceived: [0.526, "briefly distracted humans object to a take-over"], TaskRobot: [0.474, "long-distracted ones accept it"]}
  NeedsToBeReminded:
    "*": {NeedsToBeReminded: [0.667, "stays distracted"], NeedsHelp: [0.2, "distracted so long she needs help"], TaskHuman: [0.133, "comes back by herself"]}
    point: {NoNeedHelp: [0.737, "reminded: back to work, she needs nothing more"], GlobalSuccess: [0.105, "and done quickly"], NeedsToBeReminded: [0.105, "missed the reminder"], WarningReceived: [0.053, "annoyed"]}
    grasp: {TaskRobot: [0.526, "she lets the robot do it"], WarningReceived: [0.474, "or objects: a reminder was enough"]}
  NeedsHelp:
    "*": {NeedsHelp: [0.923, "she stays stuck"], GlobalSuccess: [0.077, "rarely she manages"]}
    point: {NeedsHelp: [0.929, "a reminder does not help"], WarningReceived: [0.071, "annoyed"]}
    grasp: {TaskRobot: [0.876, "help is welcome"], WarningReceived: [0.124, "unless she mistrusts the robot"]}
  NoNeedHelp:
    "*": {TaskHuman: [0.5, "she carries on"], GlobalSuccess: [0.389, "and finishes"], NoNeedHelp: [0.111, "as before"]}
    point: {NoNeedHelp: [0.45, "a needless reminder"], WarningReceived: [0.4, "annoys a human who is fine"], GlobalSuccess: [0.15, "she finishes anyway"]}
    grasp: {WarningReceived: [0.75, "unwanted help draws a warning"], TaskRobot: [0.15, "or is tolerated"], NoNeedHelp: [0.1, "not yet"]}
  WarningReceived:
    cancel: {NoNeedHelp: [0.526, "backing off: she did not need help"], TaskHuman: [0.316, "the task is hers again"], GlobalSuccess: [0.158, "she finishes"]}
    grasp: {WarningReceived: [0.882, "pressing on draws more warnings"], TaskRobot: [0.118, "she gives in"]}
    "*": {WarningReceived: [0.824, "she keeps warning while the robot does not back off"], NoNeedHelp: [0.176, "she goes back to work"]}
  TaskRobot:
    cancel: {TaskHuman: [1.0, "the task goes back to her"]}
    "*": {TaskRobot: [0.95, "the arm's take-over goes on whatever the robot decides but cancel (the arm's rule); the builder moves the take-over's pace of this into GlobalSuccess"], WarningReceived: [0.05, "she changes her mind"]}
observation:
  gesture:  # P(HAR label | state): the robot's own guess of what each state looks like, HAR errors included
    TaskHuman: {graspAttempt: [0.45, "a working human reaches for the product"], idle: [0.4, "or looks at it"], warnRobot: [0.08, "grasps read as warnings by HAR"], lookAround: [0.05, "a look away is what NoFocus means"], walkAway: [0.02, "rare"]}
    MayNotBeCapable: {graspAttempt: [0.6, "repeated attempts"], idle: [0.2, "pauses between attempts"], warnRobot: [0.1, "attempts read as warnings"], lookAround: [0.07, "looks for help"], walkAway: [0.03, "rare"]}
    MayBeTired: {idle: [0.55, "a tired human stands still"], lookAround: [0.15, "looks around"], graspAttempt: [0.15, "weak attempts"], walkAway: [0.1, "starts to leave"], warnRobot: [0.05, "misread"]}
    NoFocus: {lookAround: [0.6, "distraction shows as looking around"], idle: [0.3, "or staring"], graspAttempt: [0.05, "rare"], warnRobot: [0.03, "rare"], walkAway: [0.02, "rare"]}
    NeedsToBeReminded: {lookAround: [0.65, "still looking around"], idle: [0.3, "or staring"], rest: [0.05, "anything else, rarely"]}
    NeedsHelp: {idle: [0.35, "stuck or exhausted"], graspAttempt: [0.3, "failing attempts: a human who cannot lift it keeps trying"], walkAway: [0.2, "gone to recover"], lookAround: [0.08, "looking for help"], warnRobot: [0.07, "failing attempts read as warnings"]}
    NoNeedHelp: {graspAttempt: [0.5, "back at work"], idle: [0.3, "evaluating"], warnRobot: [0.1, "misread grasps"], lookAround: [0.08, "glances"], walkAway: [0.02, "rare"]}
    WarningReceived: {warnRobot: [0.75, "the stop gesture"], graspAttempt: [0.15, "stop gestures read as grasps by HAR"], idle: [0.08, "missed gesture"], rest: [0.02, "rare"]}
    GlobalSuccess: {idle: [0.6, "done: standing"], graspAttempt: [0.25, "still placing"], rest: [0.15, "anything else"]}
    GlobalFail: {idle: [0.4, "standing"], walkAway: [0.3, "or gone"], rest: [0.3, "anything else"]}
    TaskRobot: {idle: [0.8, "watching the robot"], lookAround: [0.1, "or around"], rest: [0.1, "anything else"]}
  detected:  # P(human detected | state)
    TaskHuman: {present: [0.98, "at the belt"], absent: [0.02, "tracking dropout"]}
    MayNotBeCapable: {present: [0.98, "at the belt"], absent: [0.02, "tracking dropout"]}
    MayBeTired: {present: [0.85, "mostly still there"], absent: [0.15, "may have left to rest"]}
    NoFocus: {present: [0.95, "distracted but there"], absent: [0.05, "wandered off"]}
    NeedsToBeReminded: {present: [0.9, "distracted but there"], absent: [0.1, "wandered off"]}
    NeedsHelp: {present: [0.6, "stuck at the belt"], absent: [0.4, "or gone to recover"]}
    NoNeedHelp: {present: [0.98, "at work"], absent: [0.02, "tracking dropout"]}
    WarningReceived: {present: [0.98, "warning in person"], absent: [0.02, "tracking dropout"]}
    GlobalSuccess: {present: [0.9, "usually there"], absent: [0.1, "or not"]}
    GlobalFail: {present: [0.6, "maybe there"], absent: [0.4, "often gone"]}
    TaskRobot: {present: [0.8, "watching"], absent: [0.2, "or gone"]}
  tray:  # P(tray sensors | state): the trays are nearly exact
    TaskHuman: {none: [0.99, "no product placed yet"], rest: [0.01, "sensor glitch"]}
    MayNotBeCapable: {none: [0.99, "no product placed yet"], rest: [0.01, "sensor glitch"]}
    MayBeTired: {none: [0.99, "no product placed yet"], rest: [0.01, "sensor glitch"]}
    NoFocus: {none: [0.99, "no product placed yet"], rest: [0.01, "sensor glitch"]}
    NeedsToBeReminded: {none: [0.99, "no product placed yet"], rest: [0.01, "sensor glitch"]}
    NeedsHelp: {none: [0.99, "no product placed yet"], rest: [0.01, "sensor glitch"]}
    NoNeedHelp: {none: [0.99, "no product placed yet"], rest: [0.01, "sensor glitch"]}
    WarningReceived: {none: [0.99, "no product placed yet"], rest: [0.01, "sensor glitch"]}
    GlobalSuccess: {success: [0.98, "a green container is occupied"], rest: [0.02, "sensor glitch"]}
    GlobalFail: {fail: [0.98, "the red container is occupied"], rest: [0.02, "sensor glitch"]}
    TaskRobot: {none: [0.99, "the robot is still carrying it"], rest: [0.01, "sensor glitch"]}
  attempt:  # P(her last grasp attempt just failed | state): the previous step read as an attempt, and no container occupied
    TaskHuman: {justFailed: [0.05, "her first attempt has not failed yet (misread gestures aside)"], noFailure: [0.95, "looking, or about to grasp"]}
    MayNotBeCapable: {justFailed: [0.6, "a lift that just failed is the first sign of doubt"], noFailure: [0.4, "between attempts"]}
    MayBeTired: {justFailed: [0.15, "a weak attempt may have failed"], noFailure: [0.85, "mostly not trying"]}
    NoFocus: {justFailed: [0.1, "a distracted attempt may have failed"], noFailure: [0.9, "looking elsewhere"]}
    NeedsToBeReminded: {justFailed: [0.05, "she has not been trying"], noFailure: [0.95, "distracted"]}
    NeedsHelp: {justFailed: [0.45, "failed again, or stopped trying after failing"], noFailure: [0.55, "stuck or gone"]}
    NoNeedHelp: {justFailed: [0.2, "back at work; a retry may fail"], noFailure: [0.8, "working"]}
    WarningReceived: {justFailed: [0.2, "a stop gesture read as an attempt the step before"], noFailure: [0.8, "warning"]}
    GlobalSuccess: {justFailed: [0.02, "the green container shows the outcome (sensor glitch aside)"], noFailure: [0.98, "done"]}
    GlobalFail: {justFailed: [0.02, "the red container shows the outcome (sensor glitch aside)"], noFailure: [0.98, "over"]}
    TaskRobot: {justFailed: [0.1, "her failed lift came just before the take-over"], noFailure: [0.9, "watching the robot"]}
