defaults:
  - default
  - _self_
friction: {enabled: false}
mass: {enabled: false}
push: {enabled: false}
