# Which human type runs each task (task index from 1), and how often a grasp fails.
# Type bands are linear from the first to the last task of a band; default_type takes what is left
# and the first task. Every type named here is the file human_<type>.yaml beside this one; the
# order (default type first, then the bands) is the order in which a task's type is drawn.
# Default preset: the authors' mood table (reference §6), with their thinker column read as our
# stubborn type (both stall and retry) and their default column as our normal type.
description: Type schedule and grasp-failure bands (cobot_drake.collab.schedule.Schedule).
default_type: normal
types:
  stubborn:
    - {tasks: [2, 11], values: [0.02, 0.20], why: "(t-1)/50: stubbornness creeps in from the second task, reaching the authors' (t+2)/50 (reference §6) by task 12; it gives the logged mix of tasks 1-10, thinker (our stubborn) 5 of 50 (AUTHORS-LOGS §6)"}
    - {tasks: [12, 16], values: [0.26, 0.30], why: "keeps growing"}
    - {tasks: [17, 21], values: [0.32, 0.34], why: "near its plateau"}
    - {tasks: [22, 31], values: [0.34, 0.46], why: "towards the logged late mix"}
    - {tasks: [32, 200], values: [0.46, 0.46], why: "the authors' reactive runs, tasks 31-40: thinker (our stubborn) 23 of 50 (AUTHORS-LOGS §6)"}
  distracted:
    - {tasks: [17, 21], values: [0.04, 0.04], why: "distraction appears in the second half"}
    - {tasks: [22, 31], values: [0.12, 0.16], why: "more often later"}
    - {tasks: [32, 200], values: [0.16, 0.16], why: "the authors' reactive runs, tasks 31-40: distracted 8 of 50 (AUTHORS-LOGS §6)"}
  tired:
    - {tasks: [12, 16], values: [0.04, 0.12], why: "fatigue appears after about ten tasks"}
    - {tasks: [17, 21], values: [0.14, 0.22], why: "and grows"}
    - {tasks: [22, 31], values: [0.30, 0.38], why: "becomes common"}
    - {tasks: [32, 200], values: [0.38, 0.38], why: "the authors' reactive runs, tasks 31-40: tired 19 of 50 (AUTHORS-LOGS §6)"}
grasp_failure:
  - {tasks: [1, 20], values: [0.2, 0.55], why: "lifting gets harder as the shift goes on; the authors' code says k/40 (reference §4); their logged human's own attempts, the reactive and the alone runs pooled (one human for every condition), succeeded 64/76 in tasks 1-10 and 43/81 in 11-20 (AUTHORS-LOGS §6), which this band gives"}
  - {tasks: [21, 30], values: [0.6, 0.6], why: "12/20 in the third quarter"}
  - {tasks: [31, 200], values: [0.7, 0.7], why: "7/10 at the end (the code's value; its comment says 80 %)"}
landing_while_arm_reaches: [0.111, "AUTHORS-LOGS §6: of 27 first take-overs decided while her grasp was in flight, 3 ended in her success; the arm reaching for the product spoils her lift (§4: robot grasps overlapping her attempts made them fail late in the shift)"]
