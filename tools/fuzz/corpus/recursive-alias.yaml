format: tandem-scene/1
name: loop
robots: &r [{name: a, platform: *r}]
