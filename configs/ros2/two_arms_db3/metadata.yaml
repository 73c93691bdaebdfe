rosbag2_bagfile_information:
  version: 5
  storage_identifier: sqlite3
  duration:
    nanoseconds: 4000000000
  starting_time:
    nanoseconds_since_epoch: 1767000000000000000
  message_count: 404
  topics_with_message_count:
    - topic_metadata:
        name: /joint_states
        type: sensor_msgs/msg/JointState
        serialization_format: cdr
        offered_qos_profiles: ''
      message_count: 401
    - topic_metadata:
        name: /rosout_text
        type: std_msgs/msg/String
        serialization_format: cdr
        offered_qos_profiles: ''
      message_count: 2
    - topic_metadata:
        name: /left_arm_controller/joint_trajectory
        type: trajectory_msgs/msg/JointTrajectory
        serialization_format: cdr
        offered_qos_profiles: ''
      message_count: 1
  compression_format: ''
  compression_mode: ''
  relative_file_paths:
    - two_arms_db3_0.db3
  files:
    - path: two_arms_db3_0.db3
      starting_time:
        nanoseconds_since_epoch: 1767000000000000000
      duration:
        nanoseconds: 4000000000
      message_count: 404
