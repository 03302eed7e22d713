// A generic-layer file with robot names planted in it: no_robot_names.py must refuse it
// (the test of the test). Not compiled.
const char* kPart = "right_arm";
const char* side = "r_";  // a fragment, joined later
std::string joint = std::string(side) + "shoulder_pitch";
const char* fine = "a // not a comment";                      // "torso" in a comment is allowed
const char* shouted = "R_SHOULDER_PITCH";                     // another case, the same name
std::string built = std::string(1, 'r') + "_shoulder_pitch";  // a fragment with its underscore
const char* robot = "icub";                                   // the robot's own name
