# The paper's temperature test (Section 4, Figs 15-16): at 20 rpm, 2000-8000 N in 1000 N steps,
# 0.5 h at each load, 2 h of cooling (cutter stopped, unloaded) between loads. Only the
# tool-body temperature probe is read, as in the paper. 15.5 h of rig time.
name: paper-temperature
interference_um: 30
sensors: [thermo_body]
steps:
  - {name: run-up-2000N, thrust_n: 0, speed_rpm: 20, duration_s: 10}
  - {name: load-2000N, thrust_n: 2000, speed_rpm: 20, duration_s: 1800}
  - {name: cool-after-2000N, thrust_n: 0, speed_rpm: 0, duration_s: 7200}
  - {name: run-up-3000N, thrust_n: 0, speed_rpm: 20, duration_s: 10}
  - {name: load-3000N, thrust_n: 3000, speed_rpm: 20, duration_s: 1800}
  - {name: cool-after-3000N, thrust_n: 0, speed_rpm: 0, duration_s: 7200}
  - {name: run-up-4000N, thrust_n: 0, speed_rpm: 20, duration_s: 10}
  - {name: load-4000N, thrust_n: 4000, speed_rpm: 20, duration_s: 1800}
  - {name: cool-after-4000N, thrust_n: 0, speed_rpm: 0, duration_s: 7200}
  - {name: run-up-5000N, thrust_n: 0, speed_rpm: 20, duration_s: 10}
  - {name: load-5000N, thrust_n: 5000, speed_rpm: 20, duration_s: 1800}
  - {name: cool-after-5000N, thrust_n: 0, speed_rpm: 0, duration_s: 7200}
  - {name: run-up-6000N, thrust_n: 0, speed_rpm: 20, duration_s: 10}
  - {name: load-6000N, thrust_n: 6000, speed_rpm: 20, duration_s: 1800}
  - {name: cool-after-6000N, thrust_n: 0, speed_rpm: 0, duration_s: 7200}
  - {name: run-up-7000N, thrust_n: 0, speed_rpm: 20, duration_s: 10}
  - {name: load-7000N, thrust_n: 7000, speed_rpm: 20, duration_s: 1800}
  - {name: cool-after-7000N, thrust_n: 0, speed_rpm: 0, duration_s: 7200}
  - {name: run-up-8000N, thrust_n: 0, speed_rpm: 20, duration_s: 10}
  - {name: load-8000N, thrust_n: 8000, speed_rpm: 20, duration_s: 1800}
  - {name: unload, thrust_n: 0, speed_rpm: 0, duration_s: 20}
