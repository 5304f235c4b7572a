# The switching control's decision for one depth frame (ara::perception::Decision).
# Poses are in the robot's base frame (base_link: foot A's sole); the header's stamp is the cloud's.
Header header
string status                 # perception::DecisionStatus: mobile, inchworm, no_points, no_surface, no_landing
string mode                   # mobile, inchworm or none
string reason                 # the status in a sentence
bool switch_on                # the paper's S = S_pa * S_am * S_hc (Eq. 1), true: mobile
bool plane_available          # S_pa (Eq. 2)
bool area_available           # S_am (Algorithm 2)
bool height_available         # S_hc (Eq. 3-4)
bool has_target
geometry_msgs/Pose target     # footprint centre, z = the surface's outward normal, x = the foot's length
float64 target_margin         # m, clearance to unsupported points
geometry_msgs/Pose[] candidates   # other supported placements, best first
float64[] candidate_margins
int32 surfaces                # planes found
float64 total_ms              # perception's wall time for this frame
