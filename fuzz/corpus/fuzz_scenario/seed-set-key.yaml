#set sensor.beams=16
name: a
include: base.yaml
