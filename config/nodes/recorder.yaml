# Parameters of the recorder node (aeroassist_ros.ros.nodes.recorder.RecorderConfig), as used by the
# node graph. Sizes in bytes, times in seconds. `ros2 run aeroassist_ros recorder --help`.
/**/recorder:
  ros__parameters:
    chunk_size_bytes: 786432   # rosbag2's MCAP default (768 KiB)
    flush_period_s: 1.0        # after a SIGKILL, at most this much recording is lost
    compression: none          # none | zstd | lz4
    discovery_period_s: 0.2
    history: keep_all          # a slow recorder holds the publishers back; nothing is lost
    depth: 1000
    batch_size: 2000
    gather_period_s: 0.002     # one wake-up per batch, not per message: CPU left to the nodes
    stop_drain_s: 0.2
    # header: log time = the header stamp (sim time) of stamped messages, /clock otherwise, so
    # `ros2 bag play` and the player replay the run in sim time.
    time_source: header
    include_hidden: false
