# The rig's structure for the physical profile: ASSUMED modal data (no modal test of the rig exists;
# the paper describes none). Operating modes with the cutter in contact with the rock at ~5 kN; the
# cutterhead mode's spring is the rock contact, so its frequency follows the load (stiffness_from).
# `tbm-rig calibrate modal BAG --out structure.yaml` identifies frequencies and damping from a record;
# `bearing_sim -p structure_file:=structure.yaml` runs the simulator on such a file.
provenance: assumed modal data for the TBM cutter test rig (docs/physics.md §5, issue 13); not measured
bearing_path_factor: 1.0
modes:
  - name: cutterhead_frame_x
    role: rig
    kind: assumed
    source: >-
      cutterhead and main shaft on the thrust cylinder's oil column, in contact with the rock along the
      load: the rock contact is the spring (stiffness_from: rock_contact), so at each load the mode is at
      sqrt(k_rock(F) / m) / 2 pi with k_rock(F) the CSM slope dFn/dp (csm.rock_tangent), 3.2e7 / 5.0e6 /
      1.9e6 N/m at 2 / 5 / 8 kN under the 6.5-inch disc: 37 / 15 / 9 Hz on 600 kg. The 600 kg modal mass
      is a guess of the cutterhead, main shaft and cylinder rod moving together (no modal test), first
      set so that the slope at 5 kN under the former 230 mm disc (8.3e6 N/m) gave 18 Hz, inside the
      10-30 Hz band of a rig frame; natural_frequency_hz (14.6 Hz, the value at 5 kN) holds only where
      no rock stiffness is given (out of contact, modal matching without a load). Damping of a bolted
      steel frame with a hydraulic cylinder (0.05); shapes unit along the load
    natural_frequency_hz: 14.6
    stiffness_from: rock_contact
    damping_ratio: 0.05
    modal_mass_kg: 600.0
    load_x: 1.0
    load_y: 0.1
    seat_x: 1.0
    disc_y: 0.2
    plausible:
      natural_frequency_hz: [8.0, 50.0]
      damping_ratio: [0.02, 0.1]
      modal_mass_kg: [300.0, 1200.0]
      load_x: [0.5, 1.5]
      load_y: [0.0, 0.2]
      seat_x: [0.5, 1.5]
      disc_y: [0.0, 0.4]
    why: >-
      the frequency is used only out of contact (in contact the rock's slope sets it, 9-37 Hz over 2-8
      kN); a bolted frame with a hydraulic cylinder damps 2-10 %; the cutterhead and main shaft on the oil
      column weigh half to twice the 600 kg guess; shapes and force shares from half to one and a half of
      unit, couplings from none to twice
  - name: frame_lateral_y
    role: rig
    kind: assumed
    source: >-
      lateral (rolling-direction) sway of the cutterhead and frame, a guess in the 10-30 Hz band of a
      rig frame; driven mainly by the rolling force, seen mainly by the disc sensor
    natural_frequency_hz: 24.0
    damping_ratio: 0.05
    modal_mass_kg: 500.0
    load_x: 0.1
    load_y: 1.0
    seat_x: 0.2
    disc_y: 1.0
    plausible:
      natural_frequency_hz: [10.0, 30.0]
      damping_ratio: [0.02, 0.1]
      modal_mass_kg: [250.0, 1000.0]
      load_x: [0.0, 0.2]
      load_y: [0.5, 1.5]
      seat_x: [0.0, 0.4]
      disc_y: [0.5, 1.5]
    why: >-
      the 10-30 Hz band of a rig frame's sway; 2-10 % damping of a bolted frame; half to twice the 500 kg
      guess; shapes and force shares from half to one and a half of unit, couplings from none to twice
  - name: cutter_seat_x
    role: local
    kind: assumed
    source: >-
      the cutter seat (the first round's guess: 180 Hz, zeta 0.05, 50 kg); driven by the normal force,
      with a 0.2 share of the rolling force and a 0.3 view from the disc sensor (assumed coupling)
    natural_frequency_hz: 180.0
    damping_ratio: 0.05
    modal_mass_kg: 50.0
    load_x: 1.0
    load_y: 0.2
    seat_x: 1.0
    disc_y: 0.3
    plausible:
      natural_frequency_hz: [100.0, 300.0]
      damping_ratio: [0.02, 0.1]
      modal_mass_kg: [25.0, 100.0]
      load_x: [0.5, 1.5]
      load_y: [0.0, 0.4]
      seat_x: [0.5, 1.5]
      disc_y: [0.0, 0.6]
    why: >-
      a seat of this size, 100-300 Hz; 2-10 % damping of a bolted joint; half to twice the 50 kg guess;
      shapes and force shares from half to one and a half of unit, couplings from none to twice
  - name: cutter_disc_y
    role: local
    kind: assumed
    source: >-
      the cutter disc and ring (the first round's guess: 320 Hz, zeta 0.04, 40 kg); driven by the rolling
      force and, through the ring's tilt, by 0.3 of the normal force (assumed coupling)
    natural_frequency_hz: 320.0
    damping_ratio: 0.04
    modal_mass_kg: 40.0
    load_x: 0.3
    load_y: 1.0
    seat_x: 0.2
    disc_y: 1.0
    plausible:
      natural_frequency_hz: [200.0, 500.0]
      damping_ratio: [0.02, 0.08]
      modal_mass_kg: [20.0, 80.0]
      load_x: [0.0, 0.6]
      load_y: [0.5, 1.5]
      seat_x: [0.0, 0.4]
      disc_y: [0.5, 1.5]
    why: >-
      a disc and ring of this size, 200-500 Hz; 2-8 % damping; half to twice the 40 kg guess; shapes and
      force shares from half to one and a half of unit, couplings from none to twice
