rosbag2_bagfile_information:
  compression_format: ''
  compression_mode: ''
  custom_data: null
  duration:
    nanoseconds: 16400000768
  files:
  - duration:
      nanoseconds: 16400000768
    message_count: 31
    path: observe-bag.mcap
    starting_time:
      nanoseconds_since_epoch: 1735689600000000000
  message_count: 31
  relative_file_paths:
  - observe-bag.mcap
  ros_distro: rosbags
  starting_time:
    nanoseconds_since_epoch: 1735689600000000000
  storage_identifier: mcap
  topics_with_message_count:
  - message_count: 18
    topic_metadata:
      name: /robot/detections
      offered_qos_profiles: []
      serialization_format: cdr
      type: vision_msgs/msg/Detection3DArray
      type_description_hash: 
        RIHS01_793f5eab9595ac1c0da07873cc859db42eae51f0ee76056db8562515d830e018
  - message_count: 13
    topic_metadata:
      name: /humans/persons/hanako/pose
      offered_qos_profiles: []
      serialization_format: cdr
      type: geometry_msgs/msg/PoseStamped
      type_description_hash: 
        RIHS01_10f3786d7d40fd2b54367835614bff85d4ad3b5dab62bf8bca0cc232d73b4cd8
  version: 9
