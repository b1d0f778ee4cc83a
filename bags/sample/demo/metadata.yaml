rosbag2_bagfile_information:
  version: 9
  storage_identifier: mcap
  duration:
    nanoseconds: 8808621509
  starting_time:
    nanoseconds_since_epoch: 1797167298759741915
  message_count: 1726
  topics_with_message_count:
  - topic_metadata:
      name: /camera/image
      type: sensor_msgs/msg/Image
      serialization_format: cdr
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline: &id001
          nsec: 4294967295
          sec: 2147483647
        depth: 10
        durability: volatile
        history: keep_last
        lifespan: *id001
        liveliness: automatic
        liveliness_lease_duration: *id001
        reliability: reliable
      type_description_hash: ''
    message_count: 0
  - topic_metadata:
      name: /episode_summary
      type: lexpol_msgs/msg/EpisodeSummary
      serialization_format: cdr
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline: &id002
          nsec: 4294967295
          sec: 2147483647
        depth: 1
        durability: transient_local
        history: keep_last
        lifespan: *id002
        liveliness: automatic
        liveliness_lease_duration: *id002
        reliability: reliable
      type_description_hash: ''
    message_count: 9
  - topic_metadata:
      name: /gated_action
      type: lexpol_msgs/msg/GatedAction
      serialization_format: cdr
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline: &id003
          nsec: 4294967295
          sec: 2147483647
        depth: 10
        durability: volatile
        history: keep_last
        lifespan: *id003
        liveliness: automatic
        liveliness_lease_duration: *id003
        reliability: reliable
      type_description_hash: ''
    message_count: 799
  - topic_metadata:
      name: /joint_states
      type: sensor_msgs/msg/JointState
      serialization_format: cdr
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline: &id004
          nsec: 4294967295
          sec: 2147483647
        depth: 10
        durability: volatile
        history: keep_last
        lifespan: *id004
        liveliness: automatic
        liveliness_lease_duration: *id004
        reliability: reliable
      type_description_hash: ''
    message_count: 98
  - topic_metadata:
      name: /observation
      type: lexpol_msgs/msg/Observation
      serialization_format: cdr
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline: &id005
          nsec: 4294967295
          sec: 2147483647
        depth: 10
        durability: volatile
        history: keep_last
        lifespan: *id005
        liveliness: automatic
        liveliness_lease_duration: *id005
        reliability: reliable
      type_description_hash: ''
    message_count: 800
  - topic_metadata:
      name: /task_context
      type: lexpol_msgs/msg/TaskContext
      serialization_format: cdr
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline: &id006
          nsec: 4294967295
          sec: 2147483647
        depth: 1
        durability: transient_local
        history: keep_last
        lifespan: *id006
        liveliness: automatic
        liveliness_lease_duration: *id006
        reliability: reliable
      type_description_hash: ''
    message_count: 10
  - topic_metadata:
      name: /task_description
      type: std_msgs/msg/String
      serialization_format: cdr
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline: &id007
          nsec: 4294967295
          sec: 2147483647
        depth: 10
        durability: volatile
        history: keep_last
        lifespan: *id007
        liveliness: automatic
        liveliness_lease_duration: *id007
        reliability: reliable
      type_description_hash: ''
    message_count: 10
  compression_format: ''
  compression_mode: ''
  relative_file_paths:
  - demo_0.mcap
  files:
  - path: demo_0.mcap
    starting_time:
      nanoseconds_since_epoch: 1797167298759741915
    duration:
      nanoseconds: 8808621509
    message_count: 1726
  custom_data: {}
  ros_distro: jazzy
