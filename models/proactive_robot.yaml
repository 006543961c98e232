# The proactive robot (paper §3.2): a POMDP with two stages of anticipation. Stage 1 guesses why
# the human is stalling (MayNotBeCapable, MayBeTired, NoFocus); stage 2, entered by planning a
# grasp, decides whether she needs help (NeedsHelp), a reminder (NeedsToBeReminded) or nothing
# (NoNeedHelp). Designed from the task alone, without data from the human simulator.
# Every number is [value, "reason"]; 'rest' spreads its mass over the unlisted outcomes.
name: proactive
description: Proactive POMDP robot with two-stage anticipation.
discount: [0.95, "a task lasts a handful of steps; the horizon covers a whole task"]
transitions:
  TaskHuman:
    idle: {TaskHuman: [0.2, "some humans just get on with it"], GlobalSuccess: [0.2, "and finish"], MayNotBeCapable: [0.2, "anticipate: a lift may fail"], MayBeTired: [0.2, "anticipate: stalling may be fatigue"], NoFocus: [0.2, "anticipate: looking away may be distraction"]}
    graspPlanning: {TaskHuman: [0.2, "planning does not change the human"], GlobalSuccess: [0.2, "she finishes"], MayNotBeCapable: [0.2, "doubt"], MayBeTired: [0.2, "fatigue"], NoFocus: [0.2, "distraction"]}
    point: {TaskHuman: [0.6, "a needless reminder"], WarningReceived: [0.2, "annoys a busy human"], GlobalSuccess: [0.2, "she finishes anyway"]}
    grasp: {WarningReceived: [0.7, "taking over from a capable human draws a warning"], TaskRobot: [0.2, "or she lets it"], TaskHuman: [0.1, "or not yet"]}
    cancel: {TaskHuman: [0.6, "nothing to cancel"], GlobalSuccess: [0.2, "she finishes"], MayNotBeCapable: [0.1, "doubt"], NoFocus: [0.1, "distraction"]}
  MayNotBeCapable:
    idle: {MayNotBeCapable: [0.55, "she keeps trying"], NeedsHelp: [0.15, "fails once more and needs help"], GlobalSuccess: [0.15, "or manages"], TaskHuman: [0.1, "it was nothing"], GlobalFail: [0.05, "time runs out"]}
    graspPlanning: {NeedsHelp: [0.35, "a prepared robot finds she needs help"], NoNeedHelp: [0.3, "or that she will manage"], MayNotBeCapable: [0.15, "still unclear"], GlobalSuccess: [0.15, "she manages"], GlobalFail: [0.05, "time runs out"]}
    point: {MayNotBeCapable: [0.6, "a reminder does not add strength"], WarningReceived: [0.2, "and irritates"], GlobalSuccess: [0.15, "she manages"], GlobalFail: [0.05, "time runs out"]}
    grasp: {TaskRobot: [0.5, "she accepts help"], WarningReceived: [0.4, "or wants another try"], GlobalFail: [0.1, "too late"]}
    cancel: {MayNotBeCapable: [0.6, "nothing to cancel"], NeedsHelp: [0.2, "fails again"], GlobalSuccess: [0.15, "or manages"], GlobalFail: [0.05, "time runs out"]}
  MayBeTired:
    idle: {MayBeTired: [0.55, "fatigue persists"], NeedsHelp: [0.25, "exhaustion: she needs help"], GlobalSuccess: [0.1, "she pulls through"], GlobalFail: [0.1, "time runs out"]}
    graspPlanning: {NeedsHelp: [0.45, "a prepared robot finds she is exhausted"], NoNeedHelp: [0.2, "or only slow"], MayBeTired: [0.15, "still unclear"], GlobalSuccess: [0.1, "she pulls through"], GlobalFail: [0.1, "time runs out"]}
    point: {MayBeTired: [0.6, "a reminder does not cure fatigue"], WarningReceived: [0.15, "and irritates"], GlobalSuccess: [0.1, "she pulls through"], GlobalFail: [0.15, "time runs out"]}
    grasp: {TaskRobot: [0.65, "a tired human accepts help"], WarningReceived: [0.25, "unless she is not tired"], GlobalFail: [0.1, "too late"]}
    cancel: {MayBeTired: [0.6, "nothing to cancel"], NeedsHelp: [0.25, "exhaustion"], GlobalFail: [0.15, "time runs out"]}
  NoFocus:
    idle: {NoFocus: [0.5, "still distracted"], NeedsToBeReminded: [0.25, "distracted long enough to need a reminder"], TaskHuman: [0.15, "attention returns"], GlobalFail: [0.1, "time runs out"]}
    graspPlanning: {NeedsToBeReminded: [0.4, "a prepared robot finds she needs a reminder"], NoNeedHelp: [0.2, "or that she is back"], NoFocus: [0.2, "still unclear"], TaskHuman: [0.1, "attention returns"], GlobalFail: [0.1, "time runs out"]}
    point: {TaskHuman: [0.45, "the reminder brings her back to the product"], NoFocus: [0.3, "a reminder before she is lost is often ignored"], WarningReceived: [0.2, "or annoys her"], GlobalFail: [0.05, "time runs out"]}
    grasp: {WarningReceived: [0.5, "briefly distracted humans object to a take-over"], TaskRobot: [0.4, "long-distracted ones accept it"], GlobalFail: [0.1, "too late"]}
    cancel: {NoFocus: [0.6, "nothing to cancel"], NeedsToBeReminded: [0.25, "distraction grows"], GlobalFail: [0.15, "time runs out"]}
  NeedsToBeReminded:
    idle: {NeedsToBeReminded: [0.55, "stays distracted"], NeedsHelp: [0.15, "distracted so long she needs help"], GlobalFail: [0.3, "time runs out"]}
    graspPlanning: {NeedsToBeReminded: [0.6, "planning does not remind"], NeedsHelp: [0.15, "needs help by now"], GlobalFail: [0.25, "time runs out"]}
    point: {TaskHuman: [0.7, "reminded: back to work"], GlobalSuccess: [0.1, "and done quickly"], NeedsToBeReminded: [0.1, "missed the reminder"], WarningReceived: [0.05, "annoyed"], GlobalFail: [0.05, "too late"]}
    grasp: {TaskRobot: [0.5, "she lets the robot do it"], WarningReceived: [0.4, "or objects: a reminder was enough"], GlobalFail: [0.1, "too late"]}
    cancel: {NeedsToBeReminded: [0.6, "nothing to cancel"], GlobalFail: [0.4, "time runs out"]}
  NeedsHelp:
    idle: {NeedsHelp: [0.6, "she stays stuck"], GlobalFail: [0.35, "and the product falls"], GlobalSuccess: [0.05, "rarely she manages"]}
    graspPlanning: {NeedsHelp: [0.65, "still stuck"], GlobalFail: [0.3, "time runs out"], GlobalSuccess: [0.05, "rarely she manages"]}
    point: {NeedsHelp: [0.65, "a reminder does not help"], GlobalFail: [0.3, "time runs out"], WarningReceived: [0.05, "annoyed"]}
    grasp: {TaskRobot: [0.85, "help is welcome"], WarningReceived: [0.1, "unless she mistrusts the robot"], GlobalFail: [0.05, "too late"]}
    cancel: {NeedsHelp: [0.6, "nothing to cancel"], GlobalFail: [0.4, "time runs out"]}
  NoNeedHelp:
    idle: {TaskHuman: [0.45, "she carries on"], GlobalSuccess: [0.35, "and finishes"], NoNeedHelp: [0.15, "as before"], GlobalFail: [0.05, "or not in time"]}
    graspPlanning: {NoNeedHelp: [0.4, "planning more changes nothing"], GlobalSuccess: [0.3, "she finishes"], TaskHuman: [0.25, "she carries on"], GlobalFail: [0.05, "or not in time"]}
    point: {NoNeedHelp: [0.45, "a needless reminder"], WarningReceived: [0.4, "annoys a human who is fine"], GlobalSuccess: [0.15, "she finishes anyway"]}
    grasp: {WarningReceived: [0.75, "unwanted help draws a warning"], TaskRobot: [0.15, "or is tolerated"], NoNeedHelp: [0.1, "not yet"]}
    cancel: {NoNeedHelp: [0.5, "nothing to cancel"], GlobalSuccess: [0.3, "she finishes"], TaskHuman: [0.2, "she carries on"]}
  WarningReceived:
    cancel: {NoNeedHelp: [0.5, "backing off: she did not need help"], TaskHuman: [0.3, "the task is hers again"], GlobalSuccess: [0.15, "she finishes"], GlobalFail: [0.05, "too late"]}
    grasp: {WarningReceived: [0.75, "pressing on draws more warnings"], TaskRobot: [0.1, "she gives in"], GlobalFail: [0.15, "time runs out"]}
    "*": {WarningReceived: [0.7, "she keeps warning while the robot does not back off"], NoNeedHelp: [0.15, "she goes back to work"], GlobalFail: [0.15, "time runs out"]}
  TaskRobot:
    grasp: {GlobalSuccess: [0.85, "the take-over places the product"], WarningReceived: [0.1, "she changes her mind"], GlobalFail: [0.05, "a miss"]}
    cancel: {TaskHuman: [0.5, "the task goes back to her"], GlobalFail: [0.5, "nobody finishes"]}
    "*": {TaskRobot: [0.6, "the task waits for the robot"], GlobalFail: [0.4, "and fails if nobody acts"]}
observation:
  gesture:  # P(HAR label | state): the robot's own guess of what each state looks like, HAR errors included
    TaskHuman: {graspAttempt: [0.4, "a working human reaches for the product"], idle: [0.4, "or looks at it"], warnRobot: [0.08, "grasps read as warnings by HAR"], lookAround: [0.1, "short glances"], walkAway: [0.02, "rare"]}
    MayNotBeCapable: {graspAttempt: [0.6, "repeated attempts"], idle: [0.2, "pauses between attempts"], warnRobot: [0.1, "attempts read as warnings"], lookAround: [0.07, "looks for help"], walkAway: [0.03, "rare"]}
    MayBeTired: {idle: [0.55, "a tired human stands still"], lookAround: [0.15, "looks around"], graspAttempt: [0.15, "weak attempts"], walkAway: [0.1, "starts to leave"], warnRobot: [0.05, "misread"]}
    NoFocus: {lookAround: [0.6, "distraction shows as looking around"], idle: [0.3, "or staring"], graspAttempt: [0.05, "rare"], warnRobot: [0.03, "rare"], walkAway: [0.02, "rare"]}
    NeedsToBeReminded: {lookAround: [0.65, "still looking around"], idle: [0.3, "or staring"], rest: [0.05, "anything else, rarely"]}
    NeedsHelp: {idle: [0.4, "stuck or exhausted"], walkAway: [0.3, "gone to recover"], graspAttempt: [0.15, "failing attempts"], lookAround: [0.1, "looking for help"], warnRobot: [0.05, "misread"]}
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
