format: tandem-scene/1
name: x
robots: []
