# The emulated rig with the live bridge: `tbm-rig up tbm_rig_ros/graphs/rig_with_bridge.yaml`, then
# open ws://localhost:8765 in Foxglove or Lichtblick (layout: tbm_rig_ros/layouts/rig.foxglove.json).
# The nodes are those of rig.yaml (tests/nodes/test_bridge_graph.py keeps them equal), plus `bridge`.
name: rig_with_bridge
parameters:
  use_sim_time: true            # rig time comes from bearing_sim's /clock
nodes:
  - name: bearing_sim
    module: tbm_rig_ros.nodes.bearing_sim
    parameters:
      use_sim_time: false       # the time master runs on its own model time
      real_time_factor: 1.0     # wall-clock pace for `tbm-rig up`; experiments run at 0 (flat out)
  - name: plc
    module: tbm_rig_ros.nodes.plc
  - name: dh5980_x
    module: tbm_rig_ros.nodes.dh5980
    parameters: {channel: seat_x, serial: DH5980-X-0417}
  - name: dh5980_y
    module: tbm_rig_ros.nodes.dh5980
    parameters: {channel: disc_y, serial: DH5980-Y-0932}
  - name: thermo_body
    module: tbm_rig_ros.nodes.thermo
  - name: recorder
    module: tbm_rig_ros.nodes.recorder
    parameters:
      output: runs/up/rig_{stamp}
      topics: [/clock, /rig/plc/state, /rig/bearing/state, /rig/bearing/vibration,
               /rig/sensors/dh5980_x/accel, /rig/sensors/dh5980_y/accel,
               /rig/sensors/thermo_body/temperature]
  - name: bridge                # Foxglove WebSocket server (tbm_rig_ros/nodes/bridge.py)
    module: tbm_rig_ros.nodes.bridge
    required: false             # a busy port ends the bridge, not the rig
    parameters:
      port: 8765                # 0: pick a free port (logged)
      host: 127.0.0.1           # 0.0.0.0 opens it to the network: no authentication
      topics: [""]              # "": the rig's topics (tbm_rig_ros/contract.py)
