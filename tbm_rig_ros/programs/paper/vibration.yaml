# The paper's vibration test (Section 4, Figs 13 and 17): 5000 N at 20 rpm with the bearing fitted
# at 25, 30 and 35 µm of interference. Each fit is installed in a set-up step with the cutter
# stopped and unloaded; both DH5980 units (cutter seat X, cutter disc Y) and the probe are read.
name: paper-vibration
interference_um: 25
sensors: [dh5980_x, dh5980_y, thermo_body]
steps:
  - {name: set-up-25um, thrust_n: 0, speed_rpm: 0, interference_um: 25, duration_s: 2}
  - {name: run-up-25um, thrust_n: 0, speed_rpm: 20, duration_s: 5}
  - {name: load-5000N-25um, thrust_n: 5000, speed_rpm: 20, duration_s: 60}
  - {name: set-up-30um, thrust_n: 0, speed_rpm: 0, interference_um: 30, duration_s: 10}
  - {name: run-up-30um, thrust_n: 0, speed_rpm: 20, duration_s: 5}
  - {name: load-5000N-30um, thrust_n: 5000, speed_rpm: 20, duration_s: 60}
  - {name: set-up-35um, thrust_n: 0, speed_rpm: 0, interference_um: 35, duration_s: 10}
  - {name: run-up-35um, thrust_n: 0, speed_rpm: 20, duration_s: 5}
  - {name: load-5000N-35um, thrust_n: 5000, speed_rpm: 20, duration_s: 60}
  - {name: unload, thrust_n: 0, speed_rpm: 0, duration_s: 10}
