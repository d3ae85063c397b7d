rosbag2_bagfile_information:
  version: 9
  storage_identifier: mcap
  duration:
    nanoseconds: 19650000000
  starting_time:
    nanoseconds_since_epoch: 0
  message_count: 2398
  topics_with_message_count:
    - topic_metadata:
        name: /rig/sensors/dh5980_y/accel
        type: tbm_rig_msgs/msg/AccelBlock
        serialization_format: cdr
        offered_qos_profiles:
          - history: unknown
            depth: 0
            reliability: reliable
            durability: volatile
            deadline:
              sec: 9223372036
              nsec: 854775807
            lifespan:
              sec: 9223372036
              nsec: 854775807
            liveliness: automatic
            liveliness_lease_duration:
              sec: 9223372036
              nsec: 854775807
            avoid_ros_namespace_conventions: false
        type_description_hash: RIHS01_196e465c38aa22c196adafe326b2ad6b4e017ff8fc28b2d2610c79466d739e29
      message_count: 393
    - topic_metadata:
        name: /rig/sensors/dh5980_x/accel
        type: tbm_rig_msgs/msg/AccelBlock
        serialization_format: cdr
        offered_qos_profiles:
          - history: unknown
            depth: 0
            reliability: reliable
            durability: volatile
            deadline:
              sec: 9223372036
              nsec: 854775807
            lifespan:
              sec: 9223372036
              nsec: 854775807
            liveliness: automatic
            liveliness_lease_duration:
              sec: 9223372036
              nsec: 854775807
            avoid_ros_namespace_conventions: false
        type_description_hash: RIHS01_196e465c38aa22c196adafe326b2ad6b4e017ff8fc28b2d2610c79466d739e29
      message_count: 393
    - topic_metadata:
        name: /rig/sensors/thermo_body/temperature
        type: sensor_msgs/msg/Temperature
        serialization_format: cdr
        offered_qos_profiles:
          - history: unknown
            depth: 0
            reliability: reliable
            durability: volatile
            deadline:
              sec: 9223372036
              nsec: 854775807
            lifespan:
              sec: 9223372036
              nsec: 854775807
            liveliness: automatic
            liveliness_lease_duration:
              sec: 9223372036
              nsec: 854775807
            avoid_ros_namespace_conventions: false
        type_description_hash: RIHS01_72514a14126ab9f8a9abec974c78e5610a367b59db5da355ff1fb982d5bad4b8
      message_count: 19
    - topic_metadata:
        name: /clock
        type: rosgraph_msgs/msg/Clock
        serialization_format: cdr
        offered_qos_profiles:
          - history: unknown
            depth: 0
            reliability: reliable
            durability: volatile
            deadline:
              sec: 9223372036
              nsec: 854775807
            lifespan:
              sec: 9223372036
              nsec: 854775807
            liveliness: automatic
            liveliness_lease_duration:
              sec: 9223372036
              nsec: 854775807
            avoid_ros_namespace_conventions: false
        type_description_hash: RIHS01_692f7a66e93a3c83e71765d033b60349ba68023a8c689a79e48078bcb5c58564
      message_count: 394
    - topic_metadata:
        name: /rig/bearing/state
        type: tbm_rig_msgs/msg/BearingState
        serialization_format: cdr
        offered_qos_profiles:
          - history: unknown
            depth: 0
            reliability: reliable
            durability: volatile
            deadline:
              sec: 9223372036
              nsec: 854775807
            lifespan:
              sec: 9223372036
              nsec: 854775807
            liveliness: automatic
            liveliness_lease_duration:
              sec: 9223372036
              nsec: 854775807
            avoid_ros_namespace_conventions: false
        type_description_hash: RIHS01_33c2a189fd9f0465aa9b4ada8fb0304e8abe71e579f8a3cd6d42bb933d0a07e6
      message_count: 393
    - topic_metadata:
        name: /rig/bearing/vibration
        type: tbm_rig_msgs/msg/VibrationBlock
        serialization_format: cdr
        offered_qos_profiles:
          - history: unknown
            depth: 0
            reliability: reliable
            durability: volatile
            deadline:
              sec: 9223372036
              nsec: 854775807
            lifespan:
              sec: 9223372036
              nsec: 854775807
            liveliness: automatic
            liveliness_lease_duration:
              sec: 9223372036
              nsec: 854775807
            avoid_ros_namespace_conventions: false
        type_description_hash: RIHS01_8450453d0a4572033c220947c2275d6d132a8a445100ae5679f5f1e86ef3c4a5
      message_count: 393
    - topic_metadata:
        name: /rig/plc/state
        type: tbm_rig_msgs/msg/PlcState
        serialization_format: cdr
        offered_qos_profiles:
          - history: unknown
            depth: 0
            reliability: reliable
            durability: volatile
            deadline:
              sec: 9223372036
              nsec: 854775807
            lifespan:
              sec: 9223372036
              nsec: 854775807
            liveliness: automatic
            liveliness_lease_duration:
              sec: 9223372036
              nsec: 854775807
            avoid_ros_namespace_conventions: false
        type_description_hash: RIHS01_a520d3509be5d1e10e1e4e436ef07e3df80ece86470fcd01d61d0e2951343be6
      message_count: 413
  compression_format: ""
  compression_mode: ""
  relative_file_paths:
    - bag_0.mcap
  files:
    - path: bag_0.mcap
      starting_time:
        nanoseconds_since_epoch: 0
      duration:
        nanoseconds: 19650000000
      message_count: 2398
  custom_data:
    tbm-rig-ros.version: 0.1.0
    program: sample-5000N-20rpm-30um
    model_profile: physical
    vibration_model: dynamics
    model.parameters_sha256: 15d1c3c750f82be7fc42e2663263819b29fd024b80d5bfb00a2450f121b05aa1
    recorder.received./clock: '394'
    recorder.written./clock: '394'
    recorder.lost./clock: '0'
    recorder.publishers./clock: '1'
    recorder.received./rig/bearing/state: '393'
    recorder.written./rig/bearing/state: '393'
    recorder.lost./rig/bearing/state: '0'
    recorder.publishers./rig/bearing/state: '1'
    recorder.received./rig/bearing/vibration: '393'
    recorder.written./rig/bearing/vibration: '393'
    recorder.lost./rig/bearing/vibration: '0'
    recorder.publishers./rig/bearing/vibration: '1'
    recorder.received./rig/plc/state: '413'
    recorder.written./rig/plc/state: '413'
    recorder.lost./rig/plc/state: '0'
    recorder.publishers./rig/plc/state: '1'
    recorder.received./rig/sensors/dh5980_x/accel: '393'
    recorder.written./rig/sensors/dh5980_x/accel: '393'
    recorder.lost./rig/sensors/dh5980_x/accel: '0'
    recorder.publishers./rig/sensors/dh5980_x/accel: '1'
    recorder.received./rig/sensors/dh5980_y/accel: '393'
    recorder.written./rig/sensors/dh5980_y/accel: '393'
    recorder.lost./rig/sensors/dh5980_y/accel: '0'
    recorder.publishers./rig/sensors/dh5980_y/accel: '1'
    recorder.received./rig/sensors/thermo_body/temperature: '19'
    recorder.written./rig/sensors/thermo_body/temperature: '19'
    recorder.lost./rig/sensors/thermo_body/temperature: '0'
    recorder.publishers./rig/sensors/thermo_body/temperature: '1'
    recorder.published_by./bearing_sim./clock: '394'
    recorder.published_by./bearing_sim./rig/bearing/state: '393'
    recorder.published_by./bearing_sim./rig/bearing/vibration: '393'
    recorder.published_by./dh5980_x./rig/sensors/dh5980_x/accel: '393'
    recorder.published_by./dh5980_y./rig/sensors/dh5980_y/accel: '393'
    recorder.published_by./plc./rig/plc/state: '413'
    recorder.published_by./thermo_body./rig/sensors/thermo_body/temperature: '19'
    recorder.published./clock: '394'
    recorder.before_recording./clock: '0'
    recorder.missing./clock: '0'
    recorder.published./rig/bearing/state: '393'
    recorder.before_recording./rig/bearing/state: '0'
    recorder.missing./rig/bearing/state: '0'
    recorder.published./rig/bearing/vibration: '393'
    recorder.before_recording./rig/bearing/vibration: '0'
    recorder.missing./rig/bearing/vibration: '0'
    recorder.published./rig/plc/state: '413'
    recorder.before_recording./rig/plc/state: '0'
    recorder.missing./rig/plc/state: '0'
    recorder.published./rig/sensors/dh5980_x/accel: '393'
    recorder.before_recording./rig/sensors/dh5980_x/accel: '0'
    recorder.missing./rig/sensors/dh5980_x/accel: '0'
    recorder.published./rig/sensors/dh5980_y/accel: '393'
    recorder.before_recording./rig/sensors/dh5980_y/accel: '0'
    recorder.missing./rig/sensors/dh5980_y/accel: '0'
    recorder.published./rig/sensors/thermo_body/temperature: '19'
    recorder.before_recording./rig/sensors/thermo_body/temperature: '0'
    recorder.missing./rig/sensors/thermo_body/temperature: '0'
    recorder.max_unflushed_age_ms: '274.3'
  ros_distro: jazzy
