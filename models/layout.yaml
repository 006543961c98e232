# Where things are in the inspection cell, in metres (world frame: x along the belt toward the red
# container, y from the worker toward the robot, z up). Read by the station (arm weld), the scene
# (product and mannequin poses) and the arm's motion (its key poses). The belt's speed after t_max is
# derived (Layout.belt_speed): the product reaches the red container at the task's drop time;
# tests/systems check models/cell.sdf against it. Every value is [value, "reason"].
description: Layout of the cell (cobot_drake.collab.layout).
arm_base: [[0.0, 0.55, 0.8], "the arm stands on its pedestal (0.25 m square, 0.8 m tall) across the belt from the worker"]
product_spot: [[0.0, 0.0, 0.84], "the shared workspace at the middle of the belt (belt top 0.80 m, product centre 4 cm above)"]
green_human: [[0.55, -0.45, 0.66], "the worker's green container, at her right hand; a product rests 6 cm above its floor (0.60 m)"]
green_robot: [[0.55, 0.5, 0.66], "the robot's green container beside its pedestal; a product rests 6 cm above its floor"]
robot_release: [[0.55, 0.5, 0.72], "the arm lets go 6 cm above where the product comes to rest in its container"]
red: [[1.75, 0.0, 0.06], "the red container on the floor past the belt's end; a product rests 6 cm above its floor"]
belt_start_x: [-1.3, "a new product enters 0.2 m inside the belt's upstream end"]
belt_end_x: [1.5, "the belt (3 m long, centred) ends here; past it the product falls"]
arrival_s: [1.0, "the belt brings each new product into the workspace over the task's first second"]
worker_at: [[0.0, -0.6, 0.0], "the worker stands 0.6 m from the belt's centre line, facing it"]
hidden: [[0.0, 0.0, -5.0], "products not in play are parked out of sight below the floor"]
