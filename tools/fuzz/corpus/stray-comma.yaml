,ormat: tandem-scene/1
name: x
-obots: []
