# Where the search stands (published on every change, latched).
Header header
string state              # waiting_for_pose, awaiting_cloud, moving, published (publish_only), returning_home, ended,
                          # paused (tf older than ~tf_timeout), waiting_for_move_base (its server gone)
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
int32 clouds_dropped      # every cloud not used: the ones below, no transform at their stamp, bad fields, all NaN, paused
int32 clouds_superseded   # replaced by a newer one before they were used (only the newest is kept)
int32 clouds_stale        # older than ~max_cloud_age when their turn came
float64 max_dropped_age_s # the oldest a dropped cloud was
int32 recognitions_skipped  # frames (not views) whose recognition a newer frame replaced
float64 elapsed_s         # since the search started
float64 latency_p50_ms    # cloud receipt to published next view (tf wait + observe + plan), the last 4,096
float64 latency_p99_ms
float64 recognition_p50_ms  # recognition of a cloud on the worker thread, after its decision is out
float64 recognition_p99_ms
int32 decisions
int32 resumed_views       # views restored from ~state_file at start (0: a new search)
int32 pauses              # times tf went missing for longer than ~tf_timeout
int32 move_base_losses    # times move_base's action server went away mid-goal
int32 no_progress         # goals given up for no progress in ~progress_timeout
