# Two rooms, two tables and four mugs: the small scene of the store tests
# (tests/apps/store_test.sh). Specs with hysteresis, a `~` threshold and a
# rule, so that a reopened store must carry more than the poses.
semap: 1
taxonomy:
  Object: null
  Room: null
  Table: Object
  Mug: Object
models:
  - name: room
    class: Room
    links:
      - name: floor
        geometry:
          - {polygon: {points: [[0, 0], [5, 0], [5, 4], [0, 4]], height: 3}}
  - name: table
    class: Table
    links:
      - name: top
        geometry:
          - {box: {size: [1.2, 0.8, 0.05]}, origin: {xyz: [0, 0, 0.725]}}
  - name: mug
    class: Mug
    links:
      - name: body
        geometry:
          - {cylinder: {radius: 0.04, length: 0.1}, origin: {xyz: [0, 0, 0.05]}}
instances:
  - {name: room_a, model: room, pose: {xyz: [0, 0, 0]}}
  - {name: room_b, model: room, pose: {xyz: [5, 0, 0]}}
  - {name: table_a, model: table, pose: {xyz: [2, 2, 0]}}
  - {name: table_b, model: table, pose: {xyz: [7, 2, 0]}}
  - {name: mug_1, model: mug, pose: {xyz: [2, 2, 0.75]}}
  - {name: mug_2, model: mug, pose: {xyz: [2.3, 2.1, 0.75]}}
  - {name: mug_3, model: mug, pose: {xyz: [7, 2, 0.75]}}
  - {name: mug_4, model: mug, pose: {xyz: [1, 1, 0]}}
relations:
  - name: in_room
    test: in
    subject: {class: Object, geometry: aabb2d}
    object: {class: Room, geometry: footprint2d}
  - name: on_table
    test: "on"
    subject: {class: Mug}
    object: {class: Table}
  - name: mug_near_mug
    test: within_range
    subject: {class: Mug}
    object: {class: Mug}
    range: 0.5
    hysteresis: {enter: 0.05, exit: 0.1}
    threshold: 0.05
rules:
  - 'Busy(t) :- Table(t), count(m : on_table(m, t)) >= 2.'
  - 'Crowded(r) :- Room(r), count(m : in_room(m, r), Mug(m)) >= 3.'
