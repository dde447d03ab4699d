# A two-floor building for navigation maps (docs/navmap.md): each floor is a
# Level instance (its pose's height is the floor, its footprint the map's
# extent), rooms with doors between them, chairs, tables, people, a shelf
# taller than the robot, a ceiling lamp above it and a rug below it.
semap: 1
taxonomy:
  Object: null
  Furniture: Object
  Table: Furniture
  Seat: Furniture
  Chair: Seat
  OfficeChair: Chair
  Storage: Furniture
  Shelf: Storage
  Lamp: Object
  Rug: Object
  Person: null
  Room: null
  Office: Room
  Lab: Room
  Lounge: Room
  Door: null
  Level: null
models:
  - name: floor_plate
    class: Level
    links:
      - name: plate
        geometry:
          - {polygon: {points: [[-0.5, -0.5], [10.5, -0.5], [10.5, 6.5], [-0.5, 6.5]], height: 0.02}}
  - name: upper_plate
    class: Level
    links:
      - name: plate
        geometry:
          - {polygon: {points: [[-0.5, -0.5], [12, -0.5], [12, 3], [10.5, 6.5], [-0.5, 6.5]], height: 0.02}}
  - name: office_room
    class: Office
    links:
      - name: space
        geometry:
          - {polygon: {points: [[0, 0], [5, 0], [5, 6], [0, 6]], height: 2.9}}
  - name: lab_room
    class: Lab
    links:
      - name: space
        geometry:
          - {polygon: {points: [[0, 0], [5, 0], [5, 6], [0, 6]], height: 2.9}}
  - name: lounge_west
    class: Lounge
    links:
      - name: space
        geometry:
          - {polygon: {points: [[0, 0], [6, 0], [6, 6], [0, 6]], height: 2.9}}
  - name: lounge_east
    class: Lounge
    links:
      - name: space
        geometry:
          - {polygon: {points: [[0, 0], [4, 0], [4, 6], [0, 6]], height: 2.9}}
  - name: door
    class: Door
    links:
      - name: leaf
        geometry:
          - {box: {size: [0.3, 1.0, 2.0]}, origin: {xyz: [0, 0, 1.0], rpy: [0, 0, 0]}}
  - name: chair
    class: OfficeChair
    links:
      - name: seat
        geometry:
          - {box: {size: [0.5, 0.5, 0.45]}, origin: {xyz: [0, 0, 0.225], rpy: [0, 0, 0]}}
      - name: back
        geometry:
          - {box: {size: [0.1, 0.5, 0.5]}, origin: {xyz: [0, 0, 0.25], rpy: [0, 0, 0]}}
    joints:
      - {name: back_mount, type: fixed, parent: seat, child: back, origin: {xyz: [-0.3, 0, 0.45], rpy: [0, 0, 0]}}
  - name: table
    class: Table
    links:
      - name: body
        geometry:
          - {box: {size: [1.2, 0.8, 0.04]}, origin: {xyz: [0, 0, 0.73], rpy: [0, 0, 0]}}
          - {box: {size: [0.05, 0.05, 0.71]}, origin: {xyz: [0.55, 0.35, 0.355], rpy: [0, 0, 0]}}
          - {box: {size: [0.05, 0.05, 0.71]}, origin: {xyz: [0.55, -0.35, 0.355], rpy: [0, 0, 0]}}
          - {box: {size: [0.05, 0.05, 0.71]}, origin: {xyz: [-0.55, 0.35, 0.355], rpy: [0, 0, 0]}}
          - {box: {size: [0.05, 0.05, 0.71]}, origin: {xyz: [-0.55, -0.35, 0.355], rpy: [0, 0, 0]}}
  - name: shelf
    class: Shelf
    links:
      - name: body
        geometry:
          - {box: {size: [0.4, 1.2, 2.2]}, origin: {xyz: [0, 0, 1.1], rpy: [0, 0, 0]}}
  - name: person
    class: Person
    links:
      - name: body
        geometry:
          - {cylinder: {radius: 0.25, length: 1.75}, origin: {xyz: [0, 0, 0.875], rpy: [0, 0, 0]}}
  - name: ceiling_lamp
    class: Lamp
    links:
      - name: shade
        geometry:
          - {box: {size: [0.4, 0.4, 0.3]}, origin: {xyz: [0, 0, 2.45], rpy: [0, 0, 0]}}
  - name: rug
    class: Rug
    links:
      - name: body
        geometry:
          - {box: {size: [2.0, 1.0, 0.01]}, origin: {xyz: [0, 0, 0.005], rpy: [0, 0, 0]}}
instances:
  # Ground floor: an office and a lab, a door between them and a front door.
  - {name: ground, model: floor_plate, pose: {xyz: [0, 0, 0]}}
  - {name: office, model: office_room, pose: {xyz: [0, 0, 0]}}
  - {name: lab, model: lab_room, pose: {xyz: [5, 0, 0]}}
  - {name: door_office_lab, model: door, pose: {xyz: [5, 3, 0]}}
  - {name: door_front, model: door, pose: {xyz: [2, 0, 0], rpy: [0, 0, 1.5707963267948966]}}
  - {name: table_1, model: table, pose: {xyz: [2.5, 2, 0]}}
  - {name: chair_1, model: chair, pose: {xyz: [2, 4, 0]}}
  - {name: chair_2, model: chair, pose: {xyz: [7, 2, 0], rpy: [0, 0, 0.5]}}
  - {name: person_1, model: person, pose: {xyz: [7.5, 4.5, 0]}}
  - {name: lamp_1, model: ceiling_lamp, pose: {xyz: [3.5, 4.5, 0]}}
  - {name: rug_1, model: rug, pose: {xyz: [8, 4.5, 0]}}
  # First floor, 3 m up, with a balcony (its plate's chamfered corner is
  # beyond the level: unknown): two lounges with a door between them.
  - {name: first, model: upper_plate, pose: {xyz: [0, 0, 3]}}
  - {name: lounge_w, model: lounge_west, pose: {xyz: [0, 0, 3]}}
  - {name: lounge_e, model: lounge_east, pose: {xyz: [6, 0, 3]}}
  - {name: door_lounges, model: door, pose: {xyz: [6, 1.5, 3]}}
  - {name: table_2, model: table, pose: {xyz: [3, 3, 3]}}
  - {name: chair_3, model: chair, pose: {xyz: [3.9, 3, 3], rpy: [0, 0, 3.141592653589793]}}
  - {name: shelf_1, model: shelf, pose: {xyz: [9.5, 4, 3]}}
  - {name: person_2, model: person, pose: {xyz: [8, 2, 3]}}
relations:
  - name: object_in_room
    test: inside
    subject: {class: Object, geometry: aabb2d}
    object: {class: Room, geometry: hull2d}
