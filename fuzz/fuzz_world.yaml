semap: 1
# A geodetic origin, so that gnss updates can place mug2 and cabinet1.
geodetic_origin: {lat: 52.2833, lon: 8.05, alt: 60.0}
taxonomy:
  Object: null
  Room: Object
  Table: Object
  Mug: Object
  Cabinet: Object
models:
  - name: room
    class: Room
    links:
      - name: floor
        geometry:
          - polygon: {points: [[0, 0], [6, 0], [6, 4], [0, 4]], height: 3}
  - name: table
    class: Table
    links:
      - name: top
        geometry:
          - box: {size: [1.0, 0.8, 0.75]}
            origin: {xyz: [0, 0, 0.375]}
  - name: mug
    class: Mug
    links:
      - name: body
        geometry:
          - cylinder: {radius: 0.04, length: 0.1}
            origin: {xyz: [0, 0, 0.05]}
  - name: cabinet
    class: Cabinet
    links:
      - name: carcass
        geometry:
          - box: {size: [0.5, 0.5, 0.6]}
            origin: {xyz: [0, 0, 0.3]}
      - name: drawer
        geometry:
          - box: {size: [0.45, 0.45, 0.2]}
    joints:
      - name: slide
        type: prismatic
        parent: carcass
        child: drawer
        origin: {xyz: [0, 0, 0.4]}
        axis: [1, 0, 0]
        limits: {lower: 0, upper: 0.4}
instances:
  - name: room1
    model: room
  - name: table1
    model: table
    parent: room1
    pose: {xyz: [2, 2, 0]}
  - name: mug1
    model: mug
    parent: table1
    pose: {xyz: [0.1, 0, 0.75]}
  - name: mug2
    model: mug
    pose: {xyz: [4, 1, 0], rpy: [0, 0, 0.5]}
  - name: cabinet1
    model: cabinet
    pose: {xyz: [5, 3, 0], quat: [0, 0, 0, 1]}
    joints: {slide: 0.2}
relations:
  - name: mug_on_table
    test: "on"
    subject: {class: Mug, geometry: aabb3d}
    object: {class: Table, geometry: aabb3d}
    gap: 0.02
  - name: object_in_room
    test: in
    subject: {class: Object, geometry: aabb2d}
    object: {class: Room, geometry: aabb2d}
    mode: strict
  - name: mug_near_cabinet
    test: within_range
    subject: {class: Mug, geometry: position2d}
    object: {class: Cabinet, geometry: obb2d}
    range: 1.5
  - name: mug_left_of_table
    test: left_of
    subject: {class: Mug, geometry: aabb3d}
    object: {class: Table, geometry: obb3d}
    model: halfspace
    scale: 1
  - name: mug_touches_drawer
    test: intersects
    subject: {class: Mug, geometry: hull3d}
    object: {class: Cabinet, geometry: body}
    per_link: true
