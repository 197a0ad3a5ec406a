layout: polar
field_of_view_deg: 119.99999787515289
min_range_m: 0
max_range_m: 10
beams: 16
range_bins: 20
sound_speed_mps: 1500
frequency_hz: 0
