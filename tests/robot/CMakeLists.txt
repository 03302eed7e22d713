# Tests of the robot layer.
