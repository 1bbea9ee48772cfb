# City drive, about 10 minutes in Karlsruhe: blocks with 90-degree corners both ways, traffic-light stops,
# a roundabout (270 deg), a short hill. Speeds of 30-50 km/h on the straights, slowing to 5-7 m/s for the
# corners (lateral acceleration at most about 3 m/s^2). The same drive as sim::city_drive() in
# src/sim/scenarios.hpp (tests/sim/test_sim_io.cpp checks that they agree).
name: city
start: {lat_deg: 49.0069, lon_deg: 8.4037, h_m: 115.0, yaw_deg: 30.0, speed_mps: 0.0}
segments:
  - stop: {duration_s: 1.0, dwell_s: 5.0}
  - accelerate: {to_mps: 12.0, duration_s: 8.0}
  - cruise: {duration_s: 20.0}
  - accelerate: {to_mps: 6.0, duration_s: 4.0}
  - turn: {angle_deg: 90, radius_m: 15, ramp_s: 3.0}
  - accelerate: {to_mps: 13.0, duration_s: 7.0}
  - cruise: {duration_s: 20.0}
  - stop: {duration_s: 6.0, dwell_s: 15.0}
  - accelerate: {to_mps: 12.0, duration_s: 8.0}
  - cruise: {duration_s: 15.0}
  - accelerate: {to_mps: 6.0, duration_s: 4.0}
  - turn: {angle_deg: -90, radius_m: 12, ramp_s: 3.0}
  - accelerate: {to_mps: 8.0, duration_s: 4.0}
  - cruise: {duration_s: 8.0}
  - accelerate: {to_mps: 5.0, duration_s: 3.0}
  - turn: {angle_deg: -90, radius_m: 10, ramp_s: 3.0}
  - accelerate: {to_mps: 14.0, duration_s: 7.0}
  - cruise: {duration_s: 30.0}
  - climb: {height_m: 6.0, duration_s: 20.0, ramp_s: 3.0}
  - cruise: {duration_s: 10.0}
  - stop: {duration_s: 7.0, dwell_s: 20.0}
  - accelerate: {to_mps: 7.0, duration_s: 5.0}
  - turn: {angle_deg: 90, radius_m: 20, ramp_s: 3.0}
  - cruise: {duration_s: 10.0}
  - turn: {angle_deg: 270, radius_m: 18, ramp_s: 3.0}
  - accelerate: {to_mps: 12.0, duration_s: 5.0}
  - cruise: {duration_s: 25.0}
  - turn: {angle_deg: -45, radius_m: 60, ramp_s: 3.0}
  - climb: {height_m: -6.0, duration_s: 25.0, ramp_s: 3.0}
  - turn: {angle_deg: 45, radius_m: 60, ramp_s: 3.0}
  - stop: {duration_s: 6.0, dwell_s: 30.0}
  - accelerate: {to_mps: 6.0, duration_s: 5.0}
  - turn: {angle_deg: -90, radius_m: 14, ramp_s: 3.0}
  - accelerate: {to_mps: 11.0, duration_s: 5.0}
  - cruise: {duration_s: 20.0}
  - accelerate: {to_mps: 6.0, duration_s: 4.0}
  - turn: {angle_deg: 90, radius_m: 14, ramp_s: 3.0}
  - accelerate: {to_mps: 15.0, duration_s: 8.0}
  - cruise: {duration_s: 40.0}
  - stop: {duration_s: 7.0, dwell_s: 10.0}
  - accelerate: {to_mps: 6.0, duration_s: 5.0}
  - turn: {angle_deg: -90, radius_m: 15, ramp_s: 3.0}
  - accelerate: {to_mps: 12.0, duration_s: 6.0}
  - cruise: {duration_s: 30.0}
  - accelerate: {to_mps: 6.0, duration_s: 4.0}
  - turn: {angle_deg: -90, radius_m: 15, ramp_s: 3.0}
  - accelerate: {to_mps: 12.0, duration_s: 6.0}
  - cruise: {duration_s: 25.0}
  - stop: {duration_s: 6.0, dwell_s: 20.0}
  - accelerate: {to_mps: 13.0, duration_s: 8.0}
  - cruise: {duration_s: 30.0}
  - accelerate: {to_mps: 6.0, duration_s: 4.0}
  - turn: {angle_deg: 90, radius_m: 16, ramp_s: 3.0}
  - accelerate: {to_mps: 12.0, duration_s: 6.0}
  - cruise: {duration_s: 30.0}
  - stop: {duration_s: 7.0, dwell_s: 20.0}
