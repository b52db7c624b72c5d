# Where the search stands (published on every change, latched).
Header header
string state              # waiting_for_pose, awaiting_cloud, moving, published (publish_only), returning_home, ended
string reason             # why it ended (or why it waits)
string policy
string object             # the class searched for ("" without recognition)
bool found                # the object was recognised
float64 coverage          # explored container area / total
float64 explored_m2
float64 total_m2
int32 views               # views taken (goals reached and observed)
int32 goals_sent
int32 goals_failed        # aborted, rejected or timed out (each blacklisted)
int64[] blacklist
int32 clouds_received
int32 clouds_dropped      # no transform at their stamp, bad fields or all NaN
float64 elapsed_s         # since the search started
float64 latency_p50_ms    # cloud receipt to published next view (observe + plan)
float64 latency_p99_ms
float64 recognition_p50_ms  # recognition of a view's cloud, after its decision is out
float64 recognition_p99_ms
int32 decisions
