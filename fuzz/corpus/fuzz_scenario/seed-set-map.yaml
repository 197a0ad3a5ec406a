#set sensor={fov_deg: 90}
name: b
sensor:
  beams: 8
