# Highway drive, about 15 minutes on the A5 north of Karlsruhe: on-ramp, 120-130 km/h with long curves
# (radius 800-2000 m), a 30 m climb and descent, a slow-down in traffic, exit ramp and stop.
name: highway
start: {lat_deg: 49.0445, lon_deg: 8.4381, h_m: 112.0, yaw_deg: 10.0, speed_mps: 0.0}
segments:
  - stop: {dwell_s: 10.0}
  - accelerate: {to_mps: 12.0, duration_s: 8.0}
  - turn: {angle_deg: -60, radius_m: 60, ramp_s: 3.0}      # on-ramp loop
  - accelerate: {to_kmh: 120, duration_s: 20.0}
  - cruise: {duration_s: 60.0}
  - turn: {angle_deg: 12, radius_m: 1500, ramp_s: 5.0}
  - cruise: {duration_s: 90.0}
  - climb: {height_m: 30.0, duration_s: 60.0, ramp_s: 10.0}
  - turn: {angle_deg: -20, radius_m: 1000, ramp_s: 5.0}
  - accelerate: {to_kmh: 130, duration_s: 15.0}
  - cruise: {distance_m: 4000}
  - climb: {height_m: -30.0, duration_s: 60.0, ramp_s: 10.0}
  - turn: {angle_deg: 15, radius_m: 2000, ramp_s: 5.0}
  - accelerate: {to_kmh: 60, duration_s: 25.0}           # traffic
  - cruise: {duration_s: 60.0}
  - accelerate: {to_kmh: 30, duration_s: 10.0}
  - cruise: {duration_s: 30.0}
  - accelerate: {to_kmh: 120, duration_s: 35.0}
  - cruise: {duration_s: 120.0}
  - turn: {angle_deg: -8, radius_m: 800, ramp_s: 5.0}
  - cruise: {duration_s: 60.0}
  - accelerate: {to_kmh: 70, duration_s: 15.0}           # exit
  - turn: {angle_deg: 90, radius_m: 120, ramp_s: 4.0}
  - accelerate: {to_kmh: 40, duration_s: 8.0}
  - turn: {angle_deg: -90, radius_m: 25, ramp_s: 3.0}
  - stop: {duration_s: 8.0, dwell_s: 20.0}
