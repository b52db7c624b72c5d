# One recognised cluster of a cloud (VFH + FLANN K-NN vote over the model store).
string class_name        # the class with most votes, or "unknown"
geometry_msgs/PoseStamped pose   # the cluster's centroid in the map frame (orientation: identity)
int32 votes              # of the K nearest training views, how many voted for class_name
int32 k
float32 nearest_distance # chi-squared distance to the nearest training view
int32 points             # points in the cluster
bool is_target           # class_name is the class the node searches for (~object)
