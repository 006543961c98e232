# The proactive robot (paper §3.2): a POMDP with two stages of anticipation. Stage 1 guesses why
# the human is stalling (MayNotBeCapable, MayBeTired, NoFocus); stage 2 decides whether she needs
# help (NeedsHelp), a reminder (NeedsToBeReminded) or nothing (NoNeedHelp). Designed from the task
# alone, without data from the human simulator. Every number is [value, "reason"]; 'rest' spreads
# its mass over the unlisted outcomes; '*' is the row of every action not listed.
#
# Semantics. A state is the human's situation; the robot's actions change it only where she can
# see them: a take-over (grasp) and a reminder (point). Idle, grasp planning and a cancel with
# nothing to cancel leave her as she was, so they share one row ('*'). Stage 2 is stage 1 that
# persisted (another failure, more fatigue, longer distraction), not something planning causes;
# planning is how the robot gets ready, so that a take-over starts at once when stage 2 comes.
#
# Time. Each situation is paired with the phase of the task clock (early, middle, late; see
# 'clock'), as NeedsHelp@late: the product can fall only once t_max has passed, so the GlobalFail
# entries of the rows below are late-phase hazards, spread over the other outcomes before that.
# A row may be given for one phase ('*@early'). The robot reads the phase off its clock, and it
# also knows whether her last attempt just failed (observation 'attempt').
name: proactive
description: Proactive POMDP robot with two-stage anticipation.
discount: [0.95, "a task lasts a handful of steps; the horizon covers a whole task"]
clock:  # the task phases of the robot's clock; the product can only fall in the late one
  middle_after_s: [8.0, "a normal task is over by then: a 3 s look at the product and a 4.5 s grasp"]
  late_before_t_max_s: [12.0, "from here on only an immediate take-over lands before the drop (3 s planning + 7.6 s to release)"]
  advance:  # P(the phase ends during one human step)
    early: [0.5, "her steps last 3-5 s, so the 8 s early phase spans about two of them"]
    middle: [0.4, "the 10 s middle phase spans two or three steps"]
transitions:  # GlobalFail entries are the late-phase hazards; before that the product cannot fall
  TaskHuman:
    "*@early": {TaskHuman: [0.6, "she is on it: a look, then a grasp"], GlobalSuccess: [0.2, "she places it"], MayNotBeCapable: [0.12, "her lift fails: lifts fail often, more so late in a shift"], NoFocus: [0.06, "she looks away"], MayBeTired: [0.02, "slow from the start"]}
    "*": {TaskHuman: [0.35, "still at it past the normal task time"], GlobalSuccess: [0.2, "she places it"], MayNotBeCapable: [0.15, "a failed lift or a stall after one"], MayBeTired: [0.1, "a stall: fatigue"], NoFocus: [0.1, "a stall: distraction"], GlobalFail: [0.1, "late: the product may fall while she is at it"]}
    point: {TaskHuman: [0.6, "a needless reminder"], WarningReceived: [0.2, "annoys a busy human"], GlobalSuccess: [0.2, "she finishes anyway"]}
    grasp: {WarningReceived: [0.7, "taking over from a capable human draws a warning"], TaskRobot: [0.2, "or she lets it"], TaskHuman: [0.1, "or not yet"]}
  MayNotBeCapable:
    "*": {MayNotBeCapable: [0.4, "she tries again"], NeedsHelp: [0.2, "stops trying: she needs help"], GlobalSuccess: [0.25, "or the retry works"], NoNeedHelp: [0.05, "or she copes in her own way"], GlobalFail: [0.1, "late: time runs out"]}
    point: {MayNotBeCapable: [0.6, "a reminder does not add strength"], WarningReceived: [0.2, "and irritates"], GlobalSuccess: [0.15, "she manages"], GlobalFail: [0.05, "late: time runs out"]}
    grasp: {TaskRobot: [0.5, "she accepts help"], WarningReceived: [0.45, "or wants another try"], GlobalFail: [0.05, "late: too late"]}
  MayBeTired:
    "*": {MayBeTired: [0.45, "fatigue persists"], NeedsHelp: [0.25, "exhaustion: she stops or leaves to rest"], GlobalSuccess: [0.15, "she pulls through"], GlobalFail: [0.15, "late: time runs out"]}
    point: {MayBeTired: [0.6, "a reminder does not cure fatigue"], WarningReceived: [0.15, "and irritates"], GlobalSuccess: [0.1, "she pulls through"], GlobalFail: [0.15, "late: time runs out"]}
    grasp: {TaskRobot: [0.65, "a tired human accepts help"], WarningReceived: [0.3, "unless she is not tired"], GlobalFail: [0.05, "late: too late"]}
  NoFocus:
    "*": {NoFocus: [0.4, "still distracted"], NeedsToBeReminded: [0.25, "distracted long enough to need a reminder"], TaskHuman: [0.2, "attention returns"], GlobalFail: [0.15, "late: time runs out"]}
    point: {NoNeedHelp: [0.55, "the reminder brings her back to the product: she needs nothing more"], NoFocus: [0.25, "a reminder before she is lost is often ignored"], WarningReceived: [0.15, "or annoys her"], GlobalFail: [0.05, "late: time runs out"]}
    grasp: {WarningReceived: [0.5, "briefly distracted humans object to a take-over"], TaskRobot: [0.45, "long-distracted ones accept it"], GlobalFail: [0.05, "late: too late"]}
  NeedsToBeReminded:
    "*": {NeedsToBeReminded: [0.5, "stays distracted"], NeedsHelp: [0.15, "distracted so long she needs help"], TaskHuman: [0.1, "comes back by herself"], GlobalFail: [0.25, "late: time runs out"]}
    point: {NoNeedHelp: [0.7, "reminded: back to work, she needs nothing more"], GlobalSuccess: [0.1, "and done quickly"], NeedsToBeReminded: [0.1, "missed the reminder"], WarningReceived: [0.05, "annoyed"], GlobalFail: [0.05, "late: too late"]}
    grasp: {TaskRobot: [0.5, "she lets the robot do it"], WarningReceived: [0.45, "or objects: a reminder was enough"], GlobalFail: [0.05, "late: too late"]}
  NeedsHelp:
    "*": {NeedsHelp: [0.6, "she stays stuck"], GlobalFail: [0.35, "late: the product falls"], GlobalSuccess: [0.05, "rarely she manages"]}
    point: {NeedsHelp: [0.65, "a reminder does not help"], GlobalFail: [0.3, "late: the product falls"], WarningReceived: [0.05, "annoyed"]}
    grasp: {TaskRobot: [0.85, "help is welcome"], WarningReceived: [0.12, "unless she mistrusts the robot"], GlobalFail: [0.03, "late: too late"]}
  NoNeedHelp:
    "*": {TaskHuman: [0.45, "she carries on"], GlobalSuccess: [0.35, "and finishes"], NoNeedHelp: [0.1, "as before"], GlobalFail: [0.1, "late: not in time"]}
    point: {NoNeedHelp: [0.45, "a needless reminder"], WarningReceived: [0.4, "annoys a human who is fine"], GlobalSuccess: [0.15, "she finishes anyway"]}
    grasp: {WarningReceived: [0.75, "unwanted help draws a warning"], TaskRobot: [0.15, "or is tolerated"], NoNeedHelp: [0.1, "not yet"]}
  WarningReceived:
    cancel: {NoNeedHelp: [0.5, "backing off: she did not need help"], TaskHuman: [0.3, "the task is hers again"], GlobalSuccess: [0.15, "she finishes"], GlobalFail: [0.05, "late: too late"]}
    grasp: {WarningReceived: [0.75, "pressing on draws more warnings"], TaskRobot: [0.1, "she gives in"], GlobalFail: [0.15, "late: time runs out"]}
    "*": {WarningReceived: [0.7, "she keeps warning while the robot does not back off"], NoNeedHelp: [0.15, "she goes back to work"], GlobalFail: [0.15, "late: time runs out"]}
  TaskRobot:
    grasp: {TaskRobot: [0.55, "a take-over lasts about 10 s (plan, reach, lift, place): a few of her steps"], GlobalSuccess: [0.4, "then the product is placed"], WarningReceived: [0.05, "she changes her mind"]}
    cancel: {TaskHuman: [0.6, "the task goes back to her"], GlobalFail: [0.4, "late: nobody finishes"]}
    "*": {TaskRobot: [0.6, "the task waits for the robot"], TaskHuman: [0.1, "she takes it back"], GlobalFail: [0.3, "late: it falls if nobody acts"]}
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
