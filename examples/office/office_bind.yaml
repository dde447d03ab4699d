# Office scene of semap (the paper's section 3.7 data set), written by
# semap-office-gen --seed 1 --objects 300 --bind-specs. Named instances: see
# examples/office/README.md (teapot_hover, conference_chair_away, chair_under_desk, ...).
semap: 1
taxonomy:
  Object: null
  Furniture: Object
  Table: Furniture
  DeskTable: Table
  ConferenceTable: Table
  RoundTable: Table
  CoffeeTable: Table
  KitchenTable: Table
  Seat: Furniture
  Chair: Seat
  OfficeChair: Chair
  ConferenceChair: Chair
  Stool: Chair
  Sofa: Seat
  Armchair: Seat
  Storage: Furniture
  Shelf: Storage
  Cabinet: Storage
  Counter: Furniture
  Device: Object
  Monitor: Device
  Laptop: Device
  Keyboard: Device
  Mouse: Device
  Phone: Device
  PC: Device
  Printer: Device
  Lamp: Device
  DeskLamp: Lamp
  Appliance: Device
  Fridge: Appliance
  CoffeeMachine: Appliance
  Container: Object
  Mug: Container
  Teapot: Container
  Bottle: Container
  Bin: Container
  Plant: Object
  Book: Object
  Binder: Object
  Whiteboard: Object
  Room: null
  Office: Room
  ConferenceRoom: Room
  Kitchen: Room
  Corridor: Room
  ComputerLab: Room
  SeminarRoom: Room
  PrinterRoom: Room
  Lounge: Room
models:
  - name: room_s1
    class: Office
    links:
      - name: space
        geometry:
          - {polygon: {points: [[0, 0], [4.8, 0], [4.8, 6.8], [0, 6.8]], height: 3}}
  - name: room_s2
    class: Office
    links:
      - name: space
        geometry:
          - {polygon: {points: [[0, 0], [4.8, 0], [4.8, 6.8], [0, 6.8]], height: 3}}
  - name: room_s3
    class: Office
    links:
      - name: space
        geometry:
          - {polygon: {points: [[0, 0], [4.8, 0], [4.8, 6.8], [0, 6.8]], height: 3}}
  - name: room_s4
    class: ConferenceRoom
    links:
      - name: space
        geometry:
          - {polygon: {points: [[0, 0], [9.8, 0], [9.8, 6.8], [0, 6.8]], height: 3}}
  - name: room_s5
    class: Office
    links:
      - name: space
        geometry:
          - {polygon: {points: [[0, 0], [4.8, 0], [4.8, 6.8], [0, 6.8]], height: 3}}
  - name: room_s6
    class: Kitchen
    links:
      - name: space
        geometry:
          - {polygon: {points: [[0, 0], [5.8, 0], [5.8, 6.8], [0, 6.8]], height: 3}}
  - name: room_s7
    class: Office
    links:
      - name: space
        geometry:
          - {polygon: {points: [[0, 0], [4.8, 0], [4.8, 6.8], [0, 6.8]], height: 3}}
  - name: room_s8
    class: PrinterRoom
    links:
      - name: space
        geometry:
          - {polygon: {points: [[0, 0], [2.8, 0], [2.8, 6.8], [0, 6.8]], height: 3}}
  - name: room_s9
    class: Office
    links:
      - name: space
        geometry:
          - {polygon: {points: [[0, 0], [3.8, 0], [3.8, 6.8], [0, 6.8]], height: 3}}
  - name: room_corridor
    class: Corridor
    links:
      - name: space
        geometry:
          - {polygon: {points: [[0, 0], [47.8, 0], [47.8, 2.8], [0, 2.8]], height: 3}}
  - name: room_n1
    class: ComputerLab
    links:
      - name: space
        geometry:
          - {polygon: {points: [[0, 0], [7.8, 0], [7.8, 3.8], [4.8, 3.8], [4.8, 7.8], [0, 7.8]], height: 3}}
  - name: room_n2
    class: Office
    links:
      - name: space
        geometry:
          - {polygon: {points: [[3, 0], [7.8, 0], [7.8, 7.8], [0, 7.8], [0, 4], [3, 4]], height: 3}}
  - name: room_n3
    class: Office
    links:
      - name: space
        geometry:
          - {polygon: {points: [[0, 0], [4.8, 0], [4.8, 7.8], [0, 7.8]], height: 3}}
  - name: room_n4
    class: SeminarRoom
    links:
      - name: space
        geometry:
          - {polygon: {points: [[0, 0], [7.8, 0], [7.8, 7.8], [0, 7.8]], height: 3}}
  - name: room_n5
    class: Office
    links:
      - name: space
        geometry:
          - {polygon: {points: [[0, 0], [4.8, 0], [4.8, 7.8], [0, 7.8]], height: 3}}
  - name: room_n6
    class: Office
    links:
      - name: space
        geometry:
          - {polygon: {points: [[0, 0], [4.8, 0], [4.8, 7.8], [0, 7.8]], height: 3}}
  - name: room_n7
    class: Office
    links:
      - name: space
        geometry:
          - {polygon: {points: [[0, 0], [3.8, 0], [3.8, 7.8], [0, 7.8]], height: 3}}
  - name: room_n8
    class: Lounge
    links:
      - name: space
        geometry:
          - {polygon: {points: [[0, 0], [7.8, 0], [7.8, 3.8], [3.8, 3.8], [3.8, 7.8], [0, 7.8]], height: 3}}
  - name: desk
    class: DeskTable
    links:
      - name: top
        geometry:
          - {box: {size: [0.8, 1.6, 0.03]}, origin: {xyz: [0, 0, 0.735], rpy: [0, 0, 0]}}
      - name: leg_1
        geometry:
          - {box: {size: [0.05, 0.05, 0.72]}, origin: {xyz: [0.35, 0.75, 0.36], rpy: [0, 0, 0]}}
      - name: leg_2
        geometry:
          - {box: {size: [0.05, 0.05, 0.72]}, origin: {xyz: [0.35, -0.75, 0.36], rpy: [0, 0, 0]}}
      - name: leg_3
        geometry:
          - {box: {size: [0.05, 0.05, 0.72]}, origin: {xyz: [-0.35, 0.75, 0.36], rpy: [0, 0, 0]}}
      - name: leg_4
        geometry:
          - {box: {size: [0.05, 0.05, 0.72]}, origin: {xyz: [-0.35, -0.75, 0.36], rpy: [0, 0, 0]}}
    joints:
      - {name: top_to_leg_1, type: fixed, parent: top, child: leg_1, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
      - {name: top_to_leg_2, type: fixed, parent: top, child: leg_2, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
      - {name: top_to_leg_3, type: fixed, parent: top, child: leg_3, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
      - {name: top_to_leg_4, type: fixed, parent: top, child: leg_4, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
  - name: desk_l
    class: DeskTable
    links:
      - name: top
        geometry:
          - {box: {size: [0.8, 1.6, 0.03]}, origin: {xyz: [0, 0, 0.735], rpy: [0, 0, 0]}}
      - name: top_wing
        geometry:
          - {box: {size: [0.8, 0.6, 0.03]}, origin: {xyz: [0.8, 0.5, 0.735], rpy: [0, 0, 0]}}
      - name: leg_1
        geometry:
          - {box: {size: [0.05, 0.05, 0.72]}, origin: {xyz: [-0.35, -0.75, 0.36], rpy: [0, 0, 0]}}
      - name: leg_2
        geometry:
          - {box: {size: [0.05, 0.05, 0.72]}, origin: {xyz: [-0.35, 0.75, 0.36], rpy: [0, 0, 0]}}
      - name: leg_3
        geometry:
          - {box: {size: [0.05, 0.05, 0.72]}, origin: {xyz: [0.35, -0.75, 0.36], rpy: [0, 0, 0]}}
      - name: leg_4
        geometry:
          - {box: {size: [0.05, 0.05, 0.72]}, origin: {xyz: [1.15, 0.75, 0.36], rpy: [0, 0, 0]}}
      - name: leg_5
        geometry:
          - {box: {size: [0.05, 0.05, 0.72]}, origin: {xyz: [1.15, 0.25, 0.36], rpy: [0, 0, 0]}}
      - name: leg_6
        geometry:
          - {box: {size: [0.05, 0.05, 0.72]}, origin: {xyz: [0.45, 0.25, 0.36], rpy: [0, 0, 0]}}
    joints:
      - {name: top_to_top_wing, type: fixed, parent: top, child: top_wing, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
      - {name: top_to_leg_1, type: fixed, parent: top, child: leg_1, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
      - {name: top_to_leg_2, type: fixed, parent: top, child: leg_2, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
      - {name: top_to_leg_3, type: fixed, parent: top, child: leg_3, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
      - {name: top_to_leg_4, type: fixed, parent: top, child: leg_4, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
      - {name: top_to_leg_5, type: fixed, parent: top, child: leg_5, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
      - {name: top_to_leg_6, type: fixed, parent: top, child: leg_6, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
  - name: conference_table
    class: ConferenceTable
    links:
      - name: top
        geometry:
          - {box: {size: [1.2, 3, 0.03]}, origin: {xyz: [0, 0, 0.725], rpy: [0, 0, 0]}}
      - name: leg_1
        geometry:
          - {box: {size: [0.06, 0.06, 0.71]}, origin: {xyz: [0.52, 1.42, 0.355], rpy: [0, 0, 0]}}
      - name: leg_2
        geometry:
          - {box: {size: [0.06, 0.06, 0.71]}, origin: {xyz: [0.52, -1.42, 0.355], rpy: [0, 0, 0]}}
      - name: leg_3
        geometry:
          - {box: {size: [0.06, 0.06, 0.71]}, origin: {xyz: [-0.52, 1.42, 0.355], rpy: [0, 0, 0]}}
      - name: leg_4
        geometry:
          - {box: {size: [0.06, 0.06, 0.71]}, origin: {xyz: [-0.52, -1.42, 0.355], rpy: [0, 0, 0]}}
    joints:
      - {name: top_to_leg_1, type: fixed, parent: top, child: leg_1, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
      - {name: top_to_leg_2, type: fixed, parent: top, child: leg_2, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
      - {name: top_to_leg_3, type: fixed, parent: top, child: leg_3, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
      - {name: top_to_leg_4, type: fixed, parent: top, child: leg_4, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
  - name: round_table
    class: RoundTable
    links:
      - name: top
        geometry:
          - {cylinder: {radius: 0.5, length: 0.03}, origin: {xyz: [0, 0, 0.735], rpy: [0, 0, 0]}}
      - name: pedestal
        geometry:
          - {cylinder: {radius: 0.3, length: 0.03}, origin: {xyz: [0, 0, 0.015], rpy: [0, 0, 0]}}
          - {cylinder: {radius: 0.04, length: 0.69}, origin: {xyz: [0, 0, 0.375], rpy: [0, 0, 0]}}
    joints:
      - {name: top_to_pedestal, type: fixed, parent: top, child: pedestal, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
  - name: coffee_table
    class: CoffeeTable
    links:
      - name: top
        geometry:
          - {box: {size: [0.6, 1, 0.03]}, origin: {xyz: [0, 0, 0.435], rpy: [0, 0, 0]}}
      - name: leg_1
        geometry:
          - {box: {size: [0.04, 0.04, 0.42]}, origin: {xyz: [0.25, 0.45, 0.21], rpy: [0, 0, 0]}}
      - name: leg_2
        geometry:
          - {box: {size: [0.04, 0.04, 0.42]}, origin: {xyz: [0.25, -0.45, 0.21], rpy: [0, 0, 0]}}
      - name: leg_3
        geometry:
          - {box: {size: [0.04, 0.04, 0.42]}, origin: {xyz: [-0.25, 0.45, 0.21], rpy: [0, 0, 0]}}
      - name: leg_4
        geometry:
          - {box: {size: [0.04, 0.04, 0.42]}, origin: {xyz: [-0.25, -0.45, 0.21], rpy: [0, 0, 0]}}
    joints:
      - {name: top_to_leg_1, type: fixed, parent: top, child: leg_1, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
      - {name: top_to_leg_2, type: fixed, parent: top, child: leg_2, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
      - {name: top_to_leg_3, type: fixed, parent: top, child: leg_3, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
      - {name: top_to_leg_4, type: fixed, parent: top, child: leg_4, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
  - name: kitchen_table
    class: KitchenTable
    links:
      - name: top
        geometry:
          - {box: {size: [0.8, 1.2, 0.03]}, origin: {xyz: [0, 0, 0.745], rpy: [0, 0, 0]}}
      - name: leg_1
        geometry:
          - {box: {size: [0.05, 0.05, 0.73]}, origin: {xyz: [0.35, 0.55, 0.365], rpy: [0, 0, 0]}}
      - name: leg_2
        geometry:
          - {box: {size: [0.05, 0.05, 0.73]}, origin: {xyz: [0.35, -0.55, 0.365], rpy: [0, 0, 0]}}
      - name: leg_3
        geometry:
          - {box: {size: [0.05, 0.05, 0.73]}, origin: {xyz: [-0.35, 0.55, 0.365], rpy: [0, 0, 0]}}
      - name: leg_4
        geometry:
          - {box: {size: [0.05, 0.05, 0.73]}, origin: {xyz: [-0.35, -0.55, 0.365], rpy: [0, 0, 0]}}
    joints:
      - {name: top_to_leg_1, type: fixed, parent: top, child: leg_1, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
      - {name: top_to_leg_2, type: fixed, parent: top, child: leg_2, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
      - {name: top_to_leg_3, type: fixed, parent: top, child: leg_3, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
      - {name: top_to_leg_4, type: fixed, parent: top, child: leg_4, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
  - name: office_chair
    class: OfficeChair
    links:
      - name: base
        geometry:
          - {box: {size: [0.32, 0.05, 0.04]}, origin: {xyz: [0.16, 0, 0.08], rpy: [0, 0, 0]}}
          - {sphere: {radius: 0.03}, origin: {xyz: [0.3, 0, 0.03], rpy: [0, 0, 0]}}
          - {box: {size: [0.32, 0.05, 0.04]}, origin: {xyz: [0.0494, 0.1522, 0.08], rpy: [0, 0, 1.2566]}}
          - {sphere: {radius: 0.03}, origin: {xyz: [0.0927, 0.2853, 0.03], rpy: [0, 0, 0]}}
          - {box: {size: [0.32, 0.05, 0.04]}, origin: {xyz: [-0.1294, 0.094, 0.08], rpy: [0, 0, 2.5133]}}
          - {sphere: {radius: 0.03}, origin: {xyz: [-0.2427, 0.1763, 0.03], rpy: [0, 0, 0]}}
          - {box: {size: [0.32, 0.05, 0.04]}, origin: {xyz: [-0.1294, -0.094, 0.08], rpy: [0, 0, 3.7699]}}
          - {sphere: {radius: 0.03}, origin: {xyz: [-0.2427, -0.1763, 0.03], rpy: [0, 0, 0]}}
          - {box: {size: [0.32, 0.05, 0.04]}, origin: {xyz: [0.0494, -0.1522, 0.08], rpy: [0, 0, 5.0265]}}
          - {sphere: {radius: 0.03}, origin: {xyz: [0.0927, -0.2853, 0.03], rpy: [0, 0, 0]}}
          - {cylinder: {radius: 0.03, length: 0.34}, origin: {xyz: [0, 0, 0.27], rpy: [0, 0, 0]}}
      - name: seat
        geometry:
          - {box: {size: [0.48, 0.48, 0.07]}, origin: {xyz: [0.02, 0, 0.035], rpy: [0, 0, 0]}}
      - name: backrest
        geometry:
          - {box: {size: [0.05, 0.44, 0.5]}, origin: {xyz: [0, 0, 0.3], rpy: [0, 0, 0]}}
          - {box: {size: [0.03, 0.06, 0.06]}, origin: {xyz: [0.01, 0, 0.03], rpy: [0, 0, 0]}}
      - name: armrest_left
        geometry:
          - {box: {size: [0.04, 0.04, 0.14]}, origin: {xyz: [0, 0, 0.07], rpy: [0, 0, 0]}}
          - {box: {size: [0.26, 0.06, 0.03]}, origin: {xyz: [0, 0, 0.155], rpy: [0, 0, 0]}}
      - name: armrest_right
        geometry:
          - {box: {size: [0.04, 0.04, 0.14]}, origin: {xyz: [0, 0, 0.07], rpy: [0, 0, 0]}}
          - {box: {size: [0.26, 0.06, 0.03]}, origin: {xyz: [0, 0, 0.155], rpy: [0, 0, 0]}}
    joints:
      - {name: swivel, type: continuous, parent: base, child: seat, origin: {xyz: [0, 0, 0.44], rpy: [0, 0, 0]}, axis: [0, 0, 1]}
      - {name: seat_to_backrest, type: fixed, parent: seat, child: backrest, origin: {xyz: [-0.26, 0, 0.07], rpy: [0, 0, 0]}}
      - {name: seat_to_armrest_left, type: fixed, parent: seat, child: armrest_left, origin: {xyz: [0, 0.26, 0.07], rpy: [0, 0, 0]}}
      - {name: seat_to_armrest_right, type: fixed, parent: seat, child: armrest_right, origin: {xyz: [0, -0.26, 0.07], rpy: [0, 0, 0]}}
  - name: conference_chair
    class: ConferenceChair
    links:
      - name: seat
        geometry:
          - {box: {size: [0.45, 0.45, 0.04]}, origin: {xyz: [0, 0, 0.44], rpy: [0, 0, 0]}}
      - name: backrest
        geometry:
          - {box: {size: [0.03, 0.43, 0.45]}, origin: {xyz: [-0.21, 0, 0.685], rpy: [0, 0, 0]}}
      - name: leg_fl
        geometry:
          - {box: {size: [0.03, 0.03, 0.42]}, origin: {xyz: [0.19, 0.19, 0.21], rpy: [0, 0, 0]}}
      - name: leg_fr
        geometry:
          - {box: {size: [0.03, 0.03, 0.42]}, origin: {xyz: [0.19, -0.19, 0.21], rpy: [0, 0, 0]}}
      - name: leg_bl
        geometry:
          - {box: {size: [0.03, 0.03, 0.42]}, origin: {xyz: [-0.19, 0.19, 0.21], rpy: [0, 0, 0]}}
      - name: leg_br
        geometry:
          - {box: {size: [0.03, 0.03, 0.42]}, origin: {xyz: [-0.19, -0.19, 0.21], rpy: [0, 0, 0]}}
    joints:
      - {name: seat_to_backrest, type: fixed, parent: seat, child: backrest, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
      - {name: seat_to_leg_fl, type: fixed, parent: seat, child: leg_fl, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
      - {name: seat_to_leg_fr, type: fixed, parent: seat, child: leg_fr, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
      - {name: seat_to_leg_bl, type: fixed, parent: seat, child: leg_bl, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
      - {name: seat_to_leg_br, type: fixed, parent: seat, child: leg_br, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
  - name: stool
    class: Stool
    links:
      - name: body
        geometry:
          - {cylinder: {radius: 0.17, length: 0.04}, origin: {xyz: [0, 0, 0.63], rpy: [0, 0, 0]}}
          - {cylinder: {radius: 0.015, length: 0.61}, origin: {xyz: [0.12, 0, 0.305], rpy: [0, 0, 0]}}
          - {cylinder: {radius: 0.015, length: 0.61}, origin: {xyz: [-0.06, 0.1039, 0.305], rpy: [0, 0, 0]}}
          - {cylinder: {radius: 0.015, length: 0.61}, origin: {xyz: [-0.06, -0.1039, 0.305], rpy: [0, 0, 0]}}
  - name: sofa
    class: Sofa
    links:
      - name: frame
        geometry:
          - {box: {size: [0.7, 1.8, 0.42]}, origin: {xyz: [0.1, 0, 0.21], rpy: [0, 0, 0]}}
          - {box: {size: [0.2, 2, 0.85]}, origin: {xyz: [-0.35, 0, 0.425], rpy: [0, 0, 0]}}
          - {box: {size: [0.7, 0.1, 0.62]}, origin: {xyz: [0.1, 0.95, 0.31], rpy: [0, 0, 0]}}
          - {box: {size: [0.7, 0.1, 0.62]}, origin: {xyz: [0.1, -0.95, 0.31], rpy: [0, 0, 0]}}
      - name: cushions
        geometry:
          - {box: {size: [0.6, 0.88, 0.1]}, origin: {xyz: [0.12, 0.45, 0.47], rpy: [0, 0, 0]}}
          - {box: {size: [0.6, 0.88, 0.1]}, origin: {xyz: [0.12, -0.45, 0.47], rpy: [0, 0, 0]}}
    joints:
      - {name: frame_to_cushions, type: fixed, parent: frame, child: cushions, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
  - name: armchair
    class: Armchair
    links:
      - name: frame
        geometry:
          - {box: {size: [0.6, 0.7, 0.42]}, origin: {xyz: [0.1, 0, 0.21], rpy: [0, 0, 0]}}
          - {box: {size: [0.2, 0.9, 0.85]}, origin: {xyz: [-0.3, 0, 0.425], rpy: [0, 0, 0]}}
          - {box: {size: [0.6, 0.1, 0.62]}, origin: {xyz: [0.1, 0.4, 0.31], rpy: [0, 0, 0]}}
          - {box: {size: [0.6, 0.1, 0.62]}, origin: {xyz: [0.1, -0.4, 0.31], rpy: [0, 0, 0]}}
      - name: cushion
        geometry:
          - {box: {size: [0.55, 0.68, 0.1]}, origin: {xyz: [0.12, 0, 0.47], rpy: [0, 0, 0]}}
    joints:
      - {name: frame_to_cushion, type: fixed, parent: frame, child: cushion, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
  - name: shelf
    class: Shelf
    links:
      - name: frame
        geometry:
          - {box: {size: [0.02, 0.8, 1.8]}, origin: {xyz: [-0.19, 0, 0.9], rpy: [0, 0, 0]}}
          - {box: {size: [0.4, 0.02, 1.8]}, origin: {xyz: [0, 0.39, 0.9], rpy: [0, 0, 0]}}
          - {box: {size: [0.4, 0.02, 1.8]}, origin: {xyz: [0, -0.39, 0.9], rpy: [0, 0, 0]}}
          - {box: {size: [0.38, 0.76, 0.02]}, origin: {xyz: [0.01, 0, 1.79], rpy: [0, 0, 0]}}
      - name: board_0
        geometry:
          - {box: {size: [0.38, 0.76, 0.02]}, origin: {xyz: [0.01, 0, 0.09], rpy: [0, 0, 0]}}
      - name: board_1
        geometry:
          - {box: {size: [0.38, 0.76, 0.02]}, origin: {xyz: [0.01, 0, 0.51], rpy: [0, 0, 0]}}
      - name: board_2
        geometry:
          - {box: {size: [0.38, 0.76, 0.02]}, origin: {xyz: [0.01, 0, 0.93], rpy: [0, 0, 0]}}
      - name: board_3
        geometry:
          - {box: {size: [0.38, 0.76, 0.02]}, origin: {xyz: [0.01, 0, 1.35], rpy: [0, 0, 0]}}
    joints:
      - {name: frame_to_board_0, type: fixed, parent: frame, child: board_0, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
      - {name: frame_to_board_1, type: fixed, parent: frame, child: board_1, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
      - {name: frame_to_board_2, type: fixed, parent: frame, child: board_2, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
      - {name: frame_to_board_3, type: fixed, parent: frame, child: board_3, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
  - name: shelf_wide
    class: Shelf
    links:
      - name: frame
        geometry:
          - {box: {size: [0.02, 1.6, 1.2]}, origin: {xyz: [-0.19, 0, 0.6], rpy: [0, 0, 0]}}
          - {box: {size: [0.4, 0.02, 1.2]}, origin: {xyz: [0, 0.79, 0.6], rpy: [0, 0, 0]}}
          - {box: {size: [0.4, 0.02, 1.2]}, origin: {xyz: [0, -0.79, 0.6], rpy: [0, 0, 0]}}
          - {box: {size: [0.38, 1.56, 0.02]}, origin: {xyz: [0.01, 0, 1.19], rpy: [0, 0, 0]}}
      - name: board_0
        geometry:
          - {box: {size: [0.38, 1.56, 0.02]}, origin: {xyz: [0.01, 0, 0.07], rpy: [0, 0, 0]}}
      - name: board_1
        geometry:
          - {box: {size: [0.38, 1.56, 0.02]}, origin: {xyz: [0.01, 0, 0.44], rpy: [0, 0, 0]}}
      - name: board_2
        geometry:
          - {box: {size: [0.38, 1.56, 0.02]}, origin: {xyz: [0.01, 0, 0.81], rpy: [0, 0, 0]}}
    joints:
      - {name: frame_to_board_0, type: fixed, parent: frame, child: board_0, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
      - {name: frame_to_board_1, type: fixed, parent: frame, child: board_1, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
      - {name: frame_to_board_2, type: fixed, parent: frame, child: board_2, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
  - name: cabinet
    class: Cabinet
    links:
      - name: body
        geometry:
          - {box: {size: [0.02, 0.8, 1]}, origin: {xyz: [-0.24, 0, 0.5], rpy: [0, 0, 0]}}
          - {box: {size: [0.48, 0.02, 1]}, origin: {xyz: [0.01, 0.39, 0.5], rpy: [0, 0, 0]}}
          - {box: {size: [0.48, 0.02, 1]}, origin: {xyz: [0.01, -0.39, 0.5], rpy: [0, 0, 0]}}
          - {box: {size: [0.48, 0.76, 0.02]}, origin: {xyz: [0.01, 0, 0.99], rpy: [0, 0, 0]}}
          - {box: {size: [0.48, 0.76, 0.02]}, origin: {xyz: [0.01, 0, 0.01], rpy: [0, 0, 0]}}
      - name: door
        geometry:
          - {box: {size: [0.02, 0.8, 1]}, origin: {xyz: [0.01, -0.4, 0.5], rpy: [0, 0, 0]}}
    joints:
      - {name: door_hinge, type: revolute, parent: body, child: door, origin: {xyz: [0.25, 0.4, 0], rpy: [0, 0, 0]}, axis: [0, 0, 1], limits: {lower: 0, upper: 1.6}}
  - name: drawer_cabinet
    class: Cabinet
    links:
      - name: body
        geometry:
          - {box: {size: [0.02, 0.45, 0.7]}, origin: {xyz: [-0.24, 0, 0.35], rpy: [0, 0, 0]}}
          - {box: {size: [0.48, 0.02, 0.7]}, origin: {xyz: [0.01, 0.215, 0.35], rpy: [0, 0, 0]}}
          - {box: {size: [0.48, 0.02, 0.7]}, origin: {xyz: [0.01, -0.215, 0.35], rpy: [0, 0, 0]}}
          - {box: {size: [0.48, 0.41, 0.02]}, origin: {xyz: [0.01, 0, 0.69], rpy: [0, 0, 0]}}
          - {box: {size: [0.48, 0.41, 0.02]}, origin: {xyz: [0.01, 0, 0.01], rpy: [0, 0, 0]}}
          - {box: {size: [0.02, 0.41, 0.33]}, origin: {xyz: [0.24, 0, 0.18], rpy: [0, 0, 0]}}
      - name: drawer
        geometry:
          - {box: {size: [0.02, 0.41, 0.3]}, origin: {xyz: [0.24, 0, 0.5], rpy: [0, 0, 0]}}
          - {box: {size: [0.44, 0.39, 0.01]}, origin: {xyz: [0.02, 0, 0.36], rpy: [0, 0, 0]}}
          - {box: {size: [0.01, 0.39, 0.2]}, origin: {xyz: [-0.2, 0, 0.46], rpy: [0, 0, 0]}}
    joints:
      - {name: drawer_slide, type: prismatic, parent: body, child: drawer, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}, axis: [1, 0, 0], limits: {lower: 0, upper: 0.35}}
  - name: fridge
    class: Fridge
    links:
      - name: body
        geometry:
          - {box: {size: [0.02, 0.6, 1.8]}, origin: {xyz: [-0.29, 0, 0.9], rpy: [0, 0, 0]}}
          - {box: {size: [0.58, 0.02, 1.8]}, origin: {xyz: [0.01, 0.29, 0.9], rpy: [0, 0, 0]}}
          - {box: {size: [0.58, 0.02, 1.8]}, origin: {xyz: [0.01, -0.29, 0.9], rpy: [0, 0, 0]}}
          - {box: {size: [0.58, 0.56, 0.02]}, origin: {xyz: [0.01, 0, 1.79], rpy: [0, 0, 0]}}
          - {box: {size: [0.58, 0.56, 0.02]}, origin: {xyz: [0.01, 0, 0.01], rpy: [0, 0, 0]}}
      - name: door
        geometry:
          - {box: {size: [0.04, 0.6, 1.78]}, origin: {xyz: [0.02, -0.3, 0.9], rpy: [0, 0, 0]}}
    joints:
      - {name: door_hinge, type: revolute, parent: body, child: door, origin: {xyz: [0.3, 0.3, 0], rpy: [0, 0, 0]}, axis: [0, 0, 1], limits: {lower: 0, upper: 1.6}}
  - name: kitchen_counter
    class: Counter
    links:
      - name: base
        geometry:
          - {box: {size: [0.58, 1.8, 0.88]}, origin: {xyz: [0, 0, 0.44], rpy: [0, 0, 0]}}
      - name: worktop
        geometry:
          - {box: {size: [0.62, 1.84, 0.04]}, origin: {xyz: [0.01, 0, 0.9], rpy: [0, 0, 0]}}
    joints:
      - {name: base_to_worktop, type: fixed, parent: base, child: worktop, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
  - name: monitor
    class: Monitor
    links:
      - name: stand
        geometry:
          - {box: {size: [0.18, 0.22, 0.015]}, origin: {xyz: [0, 0, 0.0075], rpy: [0, 0, 0]}}
          - {box: {size: [0.03, 0.05, 0.3]}, origin: {xyz: [-0.03, 0, 0.165], rpy: [0, 0, 0]}}
      - name: screen
        geometry:
          - {box: {size: [0.025, 0.56, 0.34]}, origin: {xyz: [0, 0, 0.42], rpy: [0, 0, 0]}}
    joints:
      - {name: stand_to_screen, type: fixed, parent: stand, child: screen, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
  - name: laptop
    class: Laptop
    links:
      - name: base
        geometry:
          - {box: {size: [0.24, 0.34, 0.02]}, origin: {xyz: [0, 0, 0.01], rpy: [0, 0, 0]}}
      - name: lid
        geometry:
          - {box: {size: [0.24, 0.34, 0.008]}, origin: {xyz: [0.12, 0, 0.004], rpy: [0, 0, 0]}}
    joints:
      - {name: lid_hinge, type: revolute, parent: base, child: lid, origin: {xyz: [-0.12, 0, 0.02], rpy: [0, 0, 0]}, axis: [0, -1, 0], limits: {lower: 0, upper: 2}}
  - name: keyboard
    class: Keyboard
    links:
      - name: body
        geometry:
          - {box: {size: [0.15, 0.44, 0.015]}, origin: {xyz: [0, 0, 0.0075], rpy: [0, 0, 0]}}
          - {box: {size: [0.11, 0.4, 0.012]}, origin: {xyz: [0, 0, 0.021], rpy: [0, 0, 0]}}
  - name: mouse
    class: Mouse
    links:
      - name: body
        geometry:
          - {mesh: {vertices: [[-0.0289, 0.0272, 0.0153], [0.0289, 0.0272, 0.0153], [-0.0289, -0.0272, 0.0153], [0.0289, -0.0272, 0.0153], [0, -0.0168, 0.0306], [0, 0.0168, 0.0306], [0, -0.0168, 0], [0, 0.0168, 0], [0.0468, 0, 0.0058], [0.0468, 0, 0.0248], [-0.0468, 0, 0.0058], [-0.0468, 0, 0.0248]], triangles: [[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4], [11, 10, 2], [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1]]}}
          - {cylinder: {radius: 0.006, length: 0.008}, origin: {xyz: [0.03, 0, 0.034], rpy: [1.5708, 0, 0]}}
  - name: phone
    class: Phone
    links:
      - name: base
        geometry:
          - {box: {size: [0.18, 0.18, 0.05]}, origin: {xyz: [0, 0, 0.025], rpy: [0, 0, 0]}}
      - name: handset
        geometry:
          - {box: {size: [0.06, 0.2, 0.04]}, origin: {xyz: [-0.04, 0, 0.07], rpy: [0, 0, 0]}}
    joints:
      - {name: base_to_handset, type: fixed, parent: base, child: handset, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
  - name: desk_lamp
    class: DeskLamp
    links:
      - name: body
        geometry:
          - {cylinder: {radius: 0.08, length: 0.02}, origin: {xyz: [0, 0, 0.01], rpy: [0, 0, 0]}}
          - {box: {size: [0.02, 0.02, 0.4]}, origin: {xyz: [0.05, 0, 0.2], rpy: [0, 0.3, 0]}}
          - {mesh: {vertices: [[0, 0, 0], [0.07, 0, 0], [0.0606, 0.035, 0], [0.035, 0.0606, 0], [0, 0.07, 0], [-0.035, 0.0606, 0], [-0.0606, 0.035, 0], [-0.07, 0, 0], [-0.0606, -0.035, 0], [-0.035, -0.0606, 0], [0, -0.07, 0], [0.035, -0.0606, 0], [0.0606, -0.035, 0], [0.03, 0, 0.1], [0.026, 0.015, 0.1], [0.015, 0.026, 0.1], [0, 0.03, 0.1], [-0.015, 0.026, 0.1], [-0.026, 0.015, 0.1], [-0.03, 0, 0.1], [-0.026, -0.015, 0.1], [-0.015, -0.026, 0.1], [0, -0.03, 0.1], [0.015, -0.026, 0.1], [0.026, -0.015, 0.1], [0, 0, 0.1]], triangles: [[0, 2, 1], [0, 3, 2], [0, 4, 3], [0, 5, 4], [0, 6, 5], [0, 7, 6], [0, 8, 7], [0, 9, 8], [0, 10, 9], [0, 11, 10], [0, 12, 11], [0, 1, 12], [1, 2, 13], [2, 14, 13], [2, 3, 14], [3, 15, 14], [3, 4, 15], [4, 16, 15], [4, 5, 16], [5, 17, 16], [5, 6, 17], [6, 18, 17], [6, 7, 18], [7, 19, 18], [7, 8, 19], [8, 20, 19], [8, 9, 20], [9, 21, 20], [9, 10, 21], [10, 22, 21], [10, 11, 22], [11, 23, 22], [11, 12, 23], [12, 24, 23], [12, 1, 24], [1, 13, 24], [13, 14, 25], [14, 15, 25], [15, 16, 25], [16, 17, 25], [17, 18, 25], [18, 19, 25], [19, 20, 25], [20, 21, 25], [21, 22, 25], [22, 23, 25], [23, 24, 25], [24, 13, 25]]}, origin: {xyz: [0.14, 0, 0.23], rpy: [0, 0, 0]}}
  - name: printer
    class: Printer
    links:
      - name: body
        geometry:
          - {box: {size: [0.45, 0.45, 0.25]}, origin: {xyz: [0, 0, 0.125], rpy: [0, 0, 0]}}
          - {box: {size: [0.42, 0.42, 0.06]}, origin: {xyz: [0, 0, 0.28], rpy: [0, 0, 0]}}
          - {box: {size: [0.15, 0.3, 0.02]}, origin: {xyz: [0.3, 0, 0.12], rpy: [0, 0, 0]}}
  - name: coffee_machine
    class: CoffeeMachine
    links:
      - name: body
        geometry:
          - {box: {size: [0.3, 0.25, 0.03]}, origin: {xyz: [0, 0, 0.015], rpy: [0, 0, 0]}}
          - {box: {size: [0.12, 0.25, 0.38]}, origin: {xyz: [-0.09, 0, 0.19], rpy: [0, 0, 0]}}
          - {box: {size: [0.3, 0.25, 0.08]}, origin: {xyz: [0, 0, 0.34], rpy: [0, 0, 0]}}
      - name: carafe
        geometry:
          - {cylinder: {radius: 0.06, length: 0.15}, origin: {xyz: [0.06, 0, 0.105], rpy: [0, 0, 0]}}
    joints:
      - {name: body_to_carafe, type: fixed, parent: body, child: carafe, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
  - name: pc
    class: PC
    links:
      - name: body
        geometry:
          - {box: {size: [0.44, 0.19, 0.43]}, origin: {xyz: [0, 0, 0.235], rpy: [0, 0, 0]}}
          - {box: {size: [0.44, 0.03, 0.02]}, origin: {xyz: [0, 0.07, 0.01], rpy: [0, 0, 0]}}
          - {box: {size: [0.44, 0.03, 0.02]}, origin: {xyz: [0, -0.07, 0.01], rpy: [0, 0, 0]}}
  - name: mug
    class: Mug
    links:
      - name: body
        geometry:
          - {mesh: {vertices: [[0, 0, 0], [0.04, 0, 0], [0.037, 0.0153, 0], [0.0283, 0.0283, 0], [0.0153, 0.037, 0], [0, 0.04, 0], [-0.0153, 0.037, 0], [-0.0283, 0.0283, 0], [-0.037, 0.0153, 0], [-0.04, 0, 0], [-0.037, -0.0153, 0], [-0.0283, -0.0283, 0], [-0.0153, -0.037, 0], [0, -0.04, 0], [0.0153, -0.037, 0], [0.0283, -0.0283, 0], [0.037, -0.0153, 0], [0.04, 0, 0.1], [0.037, 0.0153, 0.1], [0.0283, 0.0283, 0.1], [0.0153, 0.037, 0.1], [0, 0.04, 0.1], [-0.0153, 0.037, 0.1], [-0.0283, 0.0283, 0.1], [-0.037, 0.0153, 0.1], [-0.04, 0, 0.1], [-0.037, -0.0153, 0.1], [-0.0283, -0.0283, 0.1], [-0.0153, -0.037, 0.1], [0, -0.04, 0.1], [0.0153, -0.037, 0.1], [0.0283, -0.0283, 0.1], [0.037, -0.0153, 0.1], [0.035, 0, 0.1], [0.0323, 0.0134, 0.1], [0.0247, 0.0247, 0.1], [0.0134, 0.0323, 0.1], [0, 0.035, 0.1], [-0.0134, 0.0323, 0.1], [-0.0247, 0.0247, 0.1], [-0.0323, 0.0134, 0.1], [-0.035, 0, 0.1], [-0.0323, -0.0134, 0.1], [-0.0247, -0.0247, 0.1], [-0.0134, -0.0323, 0.1], [0, -0.035, 0.1], [0.0134, -0.0323, 0.1], [0.0247, -0.0247, 0.1], [0.0323, -0.0134, 0.1], [0.035, 0, 0.008], [0.0323, 0.0134, 0.008], [0.0247, 0.0247, 0.008], [0.0134, 0.0323, 0.008], [0, 0.035, 0.008], [-0.0134, 0.0323, 0.008], [-0.0247, 0.0247, 0.008], [-0.0323, 0.0134, 0.008], [-0.035, 0, 0.008], [-0.0323, -0.0134, 0.008], [-0.0247, -0.0247, 0.008], [-0.0134, -0.0323, 0.008], [0, -0.035, 0.008], [0.0134, -0.0323, 0.008], [0.0247, -0.0247, 0.008], [0.0323, -0.0134, 0.008], [0, 0, 0.008]], triangles: [[0, 2, 1], [0, 3, 2], [0, 4, 3], [0, 5, 4], [0, 6, 5], [0, 7, 6], [0, 8, 7], [0, 9, 8], [0, 10, 9], [0, 11, 10], [0, 12, 11], [0, 13, 12], [0, 14, 13], [0, 15, 14], [0, 16, 15], [0, 1, 16], [1, 2, 17], [2, 18, 17], [2, 3, 18], [3, 19, 18], [3, 4, 19], [4, 20, 19], [4, 5, 20], [5, 21, 20], [5, 6, 21], [6, 22, 21], [6, 7, 22], [7, 23, 22], [7, 8, 23], [8, 24, 23], [8, 9, 24], [9, 25, 24], [9, 10, 25], [10, 26, 25], [10, 11, 26], [11, 27, 26], [11, 12, 27], [12, 28, 27], [12, 13, 28], [13, 29, 28], [13, 14, 29], [14, 30, 29], [14, 15, 30], [15, 31, 30], [15, 16, 31], [16, 32, 31], [16, 1, 32], [1, 17, 32], [17, 18, 33], [18, 34, 33], [18, 19, 34], [19, 35, 34], [19, 20, 35], [20, 36, 35], [20, 21, 36], [21, 37, 36], [21, 22, 37], [22, 38, 37], [22, 23, 38], [23, 39, 38], [23, 24, 39], [24, 40, 39], [24, 25, 40], [25, 41, 40], [25, 26, 41], [26, 42, 41], [26, 27, 42], [27, 43, 42], [27, 28, 43], [28, 44, 43], [28, 29, 44], [29, 45, 44], [29, 30, 45], [30, 46, 45], [30, 31, 46], [31, 47, 46], [31, 32, 47], [32, 48, 47], [32, 17, 48], [17, 33, 48], [33, 34, 49], [34, 50, 49], [34, 35, 50], [35, 51, 50], [35, 36, 51], [36, 52, 51], [36, 37, 52], [37, 53, 52], [37, 38, 53], [38, 54, 53], [38, 39, 54], [39, 55, 54], [39, 40, 55], [40, 56, 55], [40, 41, 56], [41, 57, 56], [41, 42, 57], [42, 58, 57], [42, 43, 58], [43, 59, 58], [43, 44, 59], [44, 60, 59], [44, 45, 60], [45, 61, 60], [45, 46, 61], [46, 62, 61], [46, 47, 62], [47, 63, 62], [47, 48, 63], [48, 64, 63], [48, 33, 64], [33, 49, 64], [49, 50, 65], [50, 51, 65], [51, 52, 65], [52, 53, 65], [53, 54, 65], [54, 55, 65], [55, 56, 65], [56, 57, 65], [57, 58, 65], [58, 59, 65], [59, 60, 65], [60, 61, 65], [61, 62, 65], [62, 63, 65], [63, 64, 65], [64, 49, 65]]}}
          - {box: {size: [0.02, 0.012, 0.06]}, origin: {xyz: [-0.05, 0, 0.05], rpy: [0, 0, 0]}}
  - name: teapot
    class: Teapot
    links:
      - name: body
        geometry:
          - {mesh: {vertices: [[0, 0, 0], [0.06, 0, 0], [0.0554, 0.023, 0], [0.0424, 0.0424, 0], [0.023, 0.0554, 0], [0, 0.06, 0], [-0.023, 0.0554, 0], [-0.0424, 0.0424, 0], [-0.0554, 0.023, 0], [-0.06, 0, 0], [-0.0554, -0.023, 0], [-0.0424, -0.0424, 0], [-0.023, -0.0554, 0], [0, -0.06, 0], [0.023, -0.0554, 0], [0.0424, -0.0424, 0], [0.0554, -0.023, 0], [0.085, 0, 0.03], [0.0785, 0.0325, 0.03], [0.0601, 0.0601, 0.03], [0.0325, 0.0785, 0.03], [0, 0.085, 0.03], [-0.0325, 0.0785, 0.03], [-0.0601, 0.0601, 0.03], [-0.0785, 0.0325, 0.03], [-0.085, 0, 0.03], [-0.0785, -0.0325, 0.03], [-0.0601, -0.0601, 0.03], [-0.0325, -0.0785, 0.03], [0, -0.085, 0.03], [0.0325, -0.0785, 0.03], [0.0601, -0.0601, 0.03], [0.0785, -0.0325, 0.03], [0.095, 0, 0.07], [0.0878, 0.0364, 0.07], [0.0672, 0.0672, 0.07], [0.0364, 0.0878, 0.07], [0, 0.095, 0.07], [-0.0364, 0.0878, 0.07], [-0.0672, 0.0672, 0.07], [-0.0878, 0.0364, 0.07], [-0.095, 0, 0.07], [-0.0878, -0.0364, 0.07], [-0.0672, -0.0672, 0.07], [-0.0364, -0.0878, 0.07], [0, -0.095, 0.07], [0.0364, -0.0878, 0.07], [0.0672, -0.0672, 0.07], [0.0878, -0.0364, 0.07], [0.085, 0, 0.11], [0.0785, 0.0325, 0.11], [0.0601, 0.0601, 0.11], [0.0325, 0.0785, 0.11], [0, 0.085, 0.11], [-0.0325, 0.0785, 0.11], [-0.0601, 0.0601, 0.11], [-0.0785, 0.0325, 0.11], [-0.085, 0, 0.11], [-0.0785, -0.0325, 0.11], [-0.0601, -0.0601, 0.11], [-0.0325, -0.0785, 0.11], [0, -0.085, 0.11], [0.0325, -0.0785, 0.11], [0.0601, -0.0601, 0.11], [0.0785, -0.0325, 0.11], [0.06, 0, 0.135], [0.0554, 0.023, 0.135], [0.0424, 0.0424, 0.135], [0.023, 0.0554, 0.135], [0, 0.06, 0.135], [-0.023, 0.0554, 0.135], [-0.0424, 0.0424, 0.135], [-0.0554, 0.023, 0.135], [-0.06, 0, 0.135], [-0.0554, -0.023, 0.135], [-0.0424, -0.0424, 0.135], [-0.023, -0.0554, 0.135], [0, -0.06, 0.135], [0.023, -0.0554, 0.135], [0.0424, -0.0424, 0.135], [0.0554, -0.023, 0.135], [0.035, 0, 0.145], [0.0323, 0.0134, 0.145], [0.0247, 0.0247, 0.145], [0.0134, 0.0323, 0.145], [0, 0.035, 0.145], [-0.0134, 0.0323, 0.145], [-0.0247, 0.0247, 0.145], [-0.0323, 0.0134, 0.145], [-0.035, 0, 0.145], [-0.0323, -0.0134, 0.145], [-0.0247, -0.0247, 0.145], [-0.0134, -0.0323, 0.145], [0, -0.035, 0.145], [0.0134, -0.0323, 0.145], [0.0247, -0.0247, 0.145], [0.0323, -0.0134, 0.145], [0, 0, 0.145]], triangles: [[0, 2, 1], [0, 3, 2], [0, 4, 3], [0, 5, 4], [0, 6, 5], [0, 7, 6], [0, 8, 7], [0, 9, 8], [0, 10, 9], [0, 11, 10], [0, 12, 11], [0, 13, 12], [0, 14, 13], [0, 15, 14], [0, 16, 15], [0, 1, 16], [1, 2, 17], [2, 18, 17], [2, 3, 18], [3, 19, 18], [3, 4, 19], [4, 20, 19], [4, 5, 20], [5, 21, 20], [5, 6, 21], [6, 22, 21], [6, 7, 22], [7, 23, 22], [7, 8, 23], [8, 24, 23], [8, 9, 24], [9, 25, 24], [9, 10, 25], [10, 26, 25], [10, 11, 26], [11, 27, 26], [11, 12, 27], [12, 28, 27], [12, 13, 28], [13, 29, 28], [13, 14, 29], [14, 30, 29], [14, 15, 30], [15, 31, 30], [15, 16, 31], [16, 32, 31], [16, 1, 32], [1, 17, 32], [17, 18, 33], [18, 34, 33], [18, 19, 34], [19, 35, 34], [19, 20, 35], [20, 36, 35], [20, 21, 36], [21, 37, 36], [21, 22, 37], [22, 38, 37], [22, 23, 38], [23, 39, 38], [23, 24, 39], [24, 40, 39], [24, 25, 40], [25, 41, 40], [25, 26, 41], [26, 42, 41], [26, 27, 42], [27, 43, 42], [27, 28, 43], [28, 44, 43], [28, 29, 44], [29, 45, 44], [29, 30, 45], [30, 46, 45], [30, 31, 46], [31, 47, 46], [31, 32, 47], [32, 48, 47], [32, 17, 48], [17, 33, 48], [33, 34, 49], [34, 50, 49], [34, 35, 50], [35, 51, 50], [35, 36, 51], [36, 52, 51], [36, 37, 52], [37, 53, 52], [37, 38, 53], [38, 54, 53], [38, 39, 54], [39, 55, 54], [39, 40, 55], [40, 56, 55], [40, 41, 56], [41, 57, 56], [41, 42, 57], [42, 58, 57], [42, 43, 58], [43, 59, 58], [43, 44, 59], [44, 60, 59], [44, 45, 60], [45, 61, 60], [45, 46, 61], [46, 62, 61], [46, 47, 62], [47, 63, 62], [47, 48, 63], [48, 64, 63], [48, 33, 64], [33, 49, 64], [49, 50, 65], [50, 66, 65], [50, 51, 66], [51, 67, 66], [51, 52, 67], [52, 68, 67], [52, 53, 68], [53, 69, 68], [53, 54, 69], [54, 70, 69], [54, 55, 70], [55, 71, 70], [55, 56, 71], [56, 72, 71], [56, 57, 72], [57, 73, 72], [57, 58, 73], [58, 74, 73], [58, 59, 74], [59, 75, 74], [59, 60, 75], [60, 76, 75], [60, 61, 76], [61, 77, 76], [61, 62, 77], [62, 78, 77], [62, 63, 78], [63, 79, 78], [63, 64, 79], [64, 80, 79], [64, 49, 80], [49, 65, 80], [65, 66, 81], [66, 82, 81], [66, 67, 82], [67, 83, 82], [67, 68, 83], [68, 84, 83], [68, 69, 84], [69, 85, 84], [69, 70, 85], [70, 86, 85], [70, 71, 86], [71, 87, 86], [71, 72, 87], [72, 88, 87], [72, 73, 88], [73, 89, 88], [73, 74, 89], [74, 90, 89], [74, 75, 90], [75, 91, 90], [75, 76, 91], [76, 92, 91], [76, 77, 92], [77, 93, 92], [77, 78, 93], [78, 94, 93], [78, 79, 94], [79, 95, 94], [79, 80, 95], [80, 96, 95], [80, 65, 96], [65, 81, 96], [81, 82, 97], [82, 83, 97], [83, 84, 97], [84, 85, 97], [85, 86, 97], [86, 87, 97], [87, 88, 97], [88, 89, 97], [89, 90, 97], [90, 91, 97], [91, 92, 97], [92, 93, 97], [93, 94, 97], [94, 95, 97], [95, 96, 97], [96, 81, 97]]}}
          - {mesh: {vertices: [[0, 0, 0], [0.018, 0, 0], [0.0146, 0.0106, 0], [0.0056, 0.0171, 0], [-0.0056, 0.0171, 0], [-0.0146, 0.0106, 0], [-0.018, 0, 0], [-0.0146, -0.0106, 0], [-0.0056, -0.0171, 0], [0.0056, -0.0171, 0], [0.0146, -0.0106, 0], [0.009, 0, 0.1], [0.0073, 0.0053, 0.1], [0.0028, 0.0086, 0.1], [-0.0028, 0.0086, 0.1], [-0.0073, 0.0053, 0.1], [-0.009, 0, 0.1], [-0.0073, -0.0053, 0.1], [-0.0028, -0.0086, 0.1], [0.0028, -0.0086, 0.1], [0.0073, -0.0053, 0.1], [0, 0, 0.1]], triangles: [[0, 2, 1], [0, 3, 2], [0, 4, 3], [0, 5, 4], [0, 6, 5], [0, 7, 6], [0, 8, 7], [0, 9, 8], [0, 10, 9], [0, 1, 10], [1, 2, 11], [2, 12, 11], [2, 3, 12], [3, 13, 12], [3, 4, 13], [4, 14, 13], [4, 5, 14], [5, 15, 14], [5, 6, 15], [6, 16, 15], [6, 7, 16], [7, 17, 16], [7, 8, 17], [8, 18, 17], [8, 9, 18], [9, 19, 18], [9, 10, 19], [10, 20, 19], [10, 1, 20], [1, 11, 20], [11, 12, 21], [12, 13, 21], [13, 14, 21], [14, 15, 21], [15, 16, 21], [16, 17, 21], [17, 18, 21], [18, 19, 21], [19, 20, 21], [20, 11, 21]]}, origin: {xyz: [0.075, 0, 0.05], rpy: [0, 0.9, 0]}}
          - {box: {size: [0.02, 0.02, 0.08]}, origin: {xyz: [-0.105, 0, 0.075], rpy: [0, 0, 0]}}
          - {sphere: {radius: 0.015}, origin: {xyz: [0, 0, 0.155], rpy: [0, 0, 0]}}
  - name: bottle
    class: Bottle
    links:
      - name: body
        geometry:
          - {mesh: {vertices: [[0, 0, 0], [0.035, 0, 0], [0.0323, 0.0134, 0], [0.0247, 0.0247, 0], [0.0134, 0.0323, 0], [0, 0.035, 0], [-0.0134, 0.0323, 0], [-0.0247, 0.0247, 0], [-0.0323, 0.0134, 0], [-0.035, 0, 0], [-0.0323, -0.0134, 0], [-0.0247, -0.0247, 0], [-0.0134, -0.0323, 0], [0, -0.035, 0], [0.0134, -0.0323, 0], [0.0247, -0.0247, 0], [0.0323, -0.0134, 0], [0.035, 0, 0.17], [0.0323, 0.0134, 0.17], [0.0247, 0.0247, 0.17], [0.0134, 0.0323, 0.17], [0, 0.035, 0.17], [-0.0134, 0.0323, 0.17], [-0.0247, 0.0247, 0.17], [-0.0323, 0.0134, 0.17], [-0.035, 0, 0.17], [-0.0323, -0.0134, 0.17], [-0.0247, -0.0247, 0.17], [-0.0134, -0.0323, 0.17], [0, -0.035, 0.17], [0.0134, -0.0323, 0.17], [0.0247, -0.0247, 0.17], [0.0323, -0.0134, 0.17], [0.015, 0, 0.21], [0.0139, 0.0057, 0.21], [0.0106, 0.0106, 0.21], [0.0057, 0.0139, 0.21], [0, 0.015, 0.21], [-0.0057, 0.0139, 0.21], [-0.0106, 0.0106, 0.21], [-0.0139, 0.0057, 0.21], [-0.015, 0, 0.21], [-0.0139, -0.0057, 0.21], [-0.0106, -0.0106, 0.21], [-0.0057, -0.0139, 0.21], [0, -0.015, 0.21], [0.0057, -0.0139, 0.21], [0.0106, -0.0106, 0.21], [0.0139, -0.0057, 0.21], [0.013, 0, 0.25], [0.012, 0.005, 0.25], [0.0092, 0.0092, 0.25], [0.005, 0.012, 0.25], [0, 0.013, 0.25], [-0.005, 0.012, 0.25], [-0.0092, 0.0092, 0.25], [-0.012, 0.005, 0.25], [-0.013, 0, 0.25], [-0.012, -0.005, 0.25], [-0.0092, -0.0092, 0.25], [-0.005, -0.012, 0.25], [0, -0.013, 0.25], [0.005, -0.012, 0.25], [0.0092, -0.0092, 0.25], [0.012, -0.005, 0.25], [0, 0, 0.25]], triangles: [[0, 2, 1], [0, 3, 2], [0, 4, 3], [0, 5, 4], [0, 6, 5], [0, 7, 6], [0, 8, 7], [0, 9, 8], [0, 10, 9], [0, 11, 10], [0, 12, 11], [0, 13, 12], [0, 14, 13], [0, 15, 14], [0, 16, 15], [0, 1, 16], [1, 2, 17], [2, 18, 17], [2, 3, 18], [3, 19, 18], [3, 4, 19], [4, 20, 19], [4, 5, 20], [5, 21, 20], [5, 6, 21], [6, 22, 21], [6, 7, 22], [7, 23, 22], [7, 8, 23], [8, 24, 23], [8, 9, 24], [9, 25, 24], [9, 10, 25], [10, 26, 25], [10, 11, 26], [11, 27, 26], [11, 12, 27], [12, 28, 27], [12, 13, 28], [13, 29, 28], [13, 14, 29], [14, 30, 29], [14, 15, 30], [15, 31, 30], [15, 16, 31], [16, 32, 31], [16, 1, 32], [1, 17, 32], [17, 18, 33], [18, 34, 33], [18, 19, 34], [19, 35, 34], [19, 20, 35], [20, 36, 35], [20, 21, 36], [21, 37, 36], [21, 22, 37], [22, 38, 37], [22, 23, 38], [23, 39, 38], [23, 24, 39], [24, 40, 39], [24, 25, 40], [25, 41, 40], [25, 26, 41], [26, 42, 41], [26, 27, 42], [27, 43, 42], [27, 28, 43], [28, 44, 43], [28, 29, 44], [29, 45, 44], [29, 30, 45], [30, 46, 45], [30, 31, 46], [31, 47, 46], [31, 32, 47], [32, 48, 47], [32, 17, 48], [17, 33, 48], [33, 34, 49], [34, 50, 49], [34, 35, 50], [35, 51, 50], [35, 36, 51], [36, 52, 51], [36, 37, 52], [37, 53, 52], [37, 38, 53], [38, 54, 53], [38, 39, 54], [39, 55, 54], [39, 40, 55], [40, 56, 55], [40, 41, 56], [41, 57, 56], [41, 42, 57], [42, 58, 57], [42, 43, 58], [43, 59, 58], [43, 44, 59], [44, 60, 59], [44, 45, 60], [45, 61, 60], [45, 46, 61], [46, 62, 61], [46, 47, 62], [47, 63, 62], [47, 48, 63], [48, 64, 63], [48, 33, 64], [33, 49, 64], [49, 50, 65], [50, 51, 65], [51, 52, 65], [52, 53, 65], [53, 54, 65], [54, 55, 65], [55, 56, 65], [56, 57, 65], [57, 58, 65], [58, 59, 65], [59, 60, 65], [60, 61, 65], [61, 62, 65], [62, 63, 65], [63, 64, 65], [64, 49, 65]]}}
      - name: cap
        geometry:
          - {cylinder: {radius: 0.014, length: 0.02}, origin: {xyz: [0, 0, 0.26], rpy: [0, 0, 0]}}
    joints:
      - {name: body_to_cap, type: fixed, parent: body, child: cap, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
  - name: bin
    class: Bin
    links:
      - name: body
        geometry:
          - {mesh: {vertices: [[0, 0, 0], [0.13, 0, 0], [0.1201, 0.0497, 0], [0.0919, 0.0919, 0], [0.0497, 0.1201, 0], [0, 0.13, 0], [-0.0497, 0.1201, 0], [-0.0919, 0.0919, 0], [-0.1201, 0.0497, 0], [-0.13, 0, 0], [-0.1201, -0.0497, 0], [-0.0919, -0.0919, 0], [-0.0497, -0.1201, 0], [0, -0.13, 0], [0.0497, -0.1201, 0], [0.0919, -0.0919, 0], [0.1201, -0.0497, 0], [0.16, 0, 0.35], [0.1478, 0.0612, 0.35], [0.1131, 0.1131, 0.35], [0.0612, 0.1478, 0.35], [0, 0.16, 0.35], [-0.0612, 0.1478, 0.35], [-0.1131, 0.1131, 0.35], [-0.1478, 0.0612, 0.35], [-0.16, 0, 0.35], [-0.1478, -0.0612, 0.35], [-0.1131, -0.1131, 0.35], [-0.0612, -0.1478, 0.35], [0, -0.16, 0.35], [0.0612, -0.1478, 0.35], [0.1131, -0.1131, 0.35], [0.1478, -0.0612, 0.35], [0.15, 0, 0.35], [0.1386, 0.0574, 0.35], [0.1061, 0.1061, 0.35], [0.0574, 0.1386, 0.35], [0, 0.15, 0.35], [-0.0574, 0.1386, 0.35], [-0.1061, 0.1061, 0.35], [-0.1386, 0.0574, 0.35], [-0.15, 0, 0.35], [-0.1386, -0.0574, 0.35], [-0.1061, -0.1061, 0.35], [-0.0574, -0.1386, 0.35], [0, -0.15, 0.35], [0.0574, -0.1386, 0.35], [0.1061, -0.1061, 0.35], [0.1386, -0.0574, 0.35], [0.12, 0, 0.012], [0.1109, 0.0459, 0.012], [0.0849, 0.0849, 0.012], [0.0459, 0.1109, 0.012], [0, 0.12, 0.012], [-0.0459, 0.1109, 0.012], [-0.0849, 0.0849, 0.012], [-0.1109, 0.0459, 0.012], [-0.12, 0, 0.012], [-0.1109, -0.0459, 0.012], [-0.0849, -0.0849, 0.012], [-0.0459, -0.1109, 0.012], [0, -0.12, 0.012], [0.0459, -0.1109, 0.012], [0.0849, -0.0849, 0.012], [0.1109, -0.0459, 0.012], [0, 0, 0.012]], triangles: [[0, 2, 1], [0, 3, 2], [0, 4, 3], [0, 5, 4], [0, 6, 5], [0, 7, 6], [0, 8, 7], [0, 9, 8], [0, 10, 9], [0, 11, 10], [0, 12, 11], [0, 13, 12], [0, 14, 13], [0, 15, 14], [0, 16, 15], [0, 1, 16], [1, 2, 17], [2, 18, 17], [2, 3, 18], [3, 19, 18], [3, 4, 19], [4, 20, 19], [4, 5, 20], [5, 21, 20], [5, 6, 21], [6, 22, 21], [6, 7, 22], [7, 23, 22], [7, 8, 23], [8, 24, 23], [8, 9, 24], [9, 25, 24], [9, 10, 25], [10, 26, 25], [10, 11, 26], [11, 27, 26], [11, 12, 27], [12, 28, 27], [12, 13, 28], [13, 29, 28], [13, 14, 29], [14, 30, 29], [14, 15, 30], [15, 31, 30], [15, 16, 31], [16, 32, 31], [16, 1, 32], [1, 17, 32], [17, 18, 33], [18, 34, 33], [18, 19, 34], [19, 35, 34], [19, 20, 35], [20, 36, 35], [20, 21, 36], [21, 37, 36], [21, 22, 37], [22, 38, 37], [22, 23, 38], [23, 39, 38], [23, 24, 39], [24, 40, 39], [24, 25, 40], [25, 41, 40], [25, 26, 41], [26, 42, 41], [26, 27, 42], [27, 43, 42], [27, 28, 43], [28, 44, 43], [28, 29, 44], [29, 45, 44], [29, 30, 45], [30, 46, 45], [30, 31, 46], [31, 47, 46], [31, 32, 47], [32, 48, 47], [32, 17, 48], [17, 33, 48], [33, 34, 49], [34, 50, 49], [34, 35, 50], [35, 51, 50], [35, 36, 51], [36, 52, 51], [36, 37, 52], [37, 53, 52], [37, 38, 53], [38, 54, 53], [38, 39, 54], [39, 55, 54], [39, 40, 55], [40, 56, 55], [40, 41, 56], [41, 57, 56], [41, 42, 57], [42, 58, 57], [42, 43, 58], [43, 59, 58], [43, 44, 59], [44, 60, 59], [44, 45, 60], [45, 61, 60], [45, 46, 61], [46, 62, 61], [46, 47, 62], [47, 63, 62], [47, 48, 63], [48, 64, 63], [48, 33, 64], [33, 49, 64], [49, 50, 65], [50, 51, 65], [51, 52, 65], [52, 53, 65], [53, 54, 65], [54, 55, 65], [55, 56, 65], [56, 57, 65], [57, 58, 65], [58, 59, 65], [59, 60, 65], [60, 61, 65], [61, 62, 65], [62, 63, 65], [63, 64, 65], [64, 49, 65]]}}
  - name: plant
    class: Plant
    links:
      - name: pot
        geometry:
          - {mesh: {vertices: [[0, 0, 0], [0.12, 0, 0], [0.1109, 0.0459, 0], [0.0849, 0.0849, 0], [0.0459, 0.1109, 0], [0, 0.12, 0], [-0.0459, 0.1109, 0], [-0.0849, 0.0849, 0], [-0.1109, 0.0459, 0], [-0.12, 0, 0], [-0.1109, -0.0459, 0], [-0.0849, -0.0849, 0], [-0.0459, -0.1109, 0], [0, -0.12, 0], [0.0459, -0.1109, 0], [0.0849, -0.0849, 0], [0.1109, -0.0459, 0], [0.16, 0, 0.3], [0.1478, 0.0612, 0.3], [0.1131, 0.1131, 0.3], [0.0612, 0.1478, 0.3], [0, 0.16, 0.3], [-0.0612, 0.1478, 0.3], [-0.1131, 0.1131, 0.3], [-0.1478, 0.0612, 0.3], [-0.16, 0, 0.3], [-0.1478, -0.0612, 0.3], [-0.1131, -0.1131, 0.3], [-0.0612, -0.1478, 0.3], [0, -0.16, 0.3], [0.0612, -0.1478, 0.3], [0.1131, -0.1131, 0.3], [0.1478, -0.0612, 0.3], [0, 0, 0.3]], triangles: [[0, 2, 1], [0, 3, 2], [0, 4, 3], [0, 5, 4], [0, 6, 5], [0, 7, 6], [0, 8, 7], [0, 9, 8], [0, 10, 9], [0, 11, 10], [0, 12, 11], [0, 13, 12], [0, 14, 13], [0, 15, 14], [0, 16, 15], [0, 1, 16], [1, 2, 17], [2, 18, 17], [2, 3, 18], [3, 19, 18], [3, 4, 19], [4, 20, 19], [4, 5, 20], [5, 21, 20], [5, 6, 21], [6, 22, 21], [6, 7, 22], [7, 23, 22], [7, 8, 23], [8, 24, 23], [8, 9, 24], [9, 25, 24], [9, 10, 25], [10, 26, 25], [10, 11, 26], [11, 27, 26], [11, 12, 27], [12, 28, 27], [12, 13, 28], [13, 29, 28], [13, 14, 29], [14, 30, 29], [14, 15, 30], [15, 31, 30], [15, 16, 31], [16, 32, 31], [16, 1, 32], [1, 17, 32], [17, 18, 33], [18, 19, 33], [19, 20, 33], [20, 21, 33], [21, 22, 33], [22, 23, 33], [23, 24, 33], [24, 25, 33], [25, 26, 33], [26, 27, 33], [27, 28, 33], [28, 29, 33], [29, 30, 33], [30, 31, 33], [31, 32, 33], [32, 17, 33]]}}
      - name: foliage
        geometry:
          - {mesh: {vertices: [[-0.1577, 0.2552, 0.3403], [0.1577, 0.2552, 0.3403], [-0.1577, -0.2552, 0.3403], [0.1577, -0.2552, 0.3403], [0, -0.1577, 0.6805], [0, 0.1577, 0.6805], [0, -0.1577, 0], [0, 0.1577, 0], [0.2552, 0, 0.13], [0.2552, 0, 0.5506], [-0.2552, 0, 0.13], [-0.2552, 0, 0.5506]], triangles: [[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4], [11, 10, 2], [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1]]}, origin: {xyz: [0, 0, 0.29], rpy: [0, 0, 0]}}
    joints:
      - {name: pot_to_foliage, type: fixed, parent: pot, child: foliage, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
  - name: small_plant
    class: Plant
    links:
      - name: pot
        geometry:
          - {mesh: {vertices: [[0, 0, 0], [0.05, 0, 0], [0.0433, 0.025, 0], [0.025, 0.0433, 0], [0, 0.05, 0], [-0.025, 0.0433, 0], [-0.0433, 0.025, 0], [-0.05, 0, 0], [-0.0433, -0.025, 0], [-0.025, -0.0433, 0], [0, -0.05, 0], [0.025, -0.0433, 0], [0.0433, -0.025, 0], [0.065, 0, 0.1], [0.0563, 0.0325, 0.1], [0.0325, 0.0563, 0.1], [0, 0.065, 0.1], [-0.0325, 0.0563, 0.1], [-0.0563, 0.0325, 0.1], [-0.065, 0, 0.1], [-0.0563, -0.0325, 0.1], [-0.0325, -0.0563, 0.1], [0, -0.065, 0.1], [0.0325, -0.0563, 0.1], [0.0563, -0.0325, 0.1], [0, 0, 0.1]], triangles: [[0, 2, 1], [0, 3, 2], [0, 4, 3], [0, 5, 4], [0, 6, 5], [0, 7, 6], [0, 8, 7], [0, 9, 8], [0, 10, 9], [0, 11, 10], [0, 12, 11], [0, 1, 12], [1, 2, 13], [2, 14, 13], [2, 3, 14], [3, 15, 14], [3, 4, 15], [4, 16, 15], [4, 5, 16], [5, 17, 16], [5, 6, 17], [6, 18, 17], [6, 7, 18], [7, 19, 18], [7, 8, 19], [8, 20, 19], [8, 9, 20], [9, 21, 20], [9, 10, 21], [10, 22, 21], [10, 11, 22], [11, 23, 22], [11, 12, 23], [12, 24, 23], [12, 1, 24], [1, 13, 24], [13, 14, 25], [14, 15, 25], [15, 16, 25], [16, 17, 25], [17, 18, 25], [18, 19, 25], [19, 20, 25], [20, 21, 25], [21, 22, 25], [22, 23, 25], [23, 24, 25], [24, 13, 25]]}}
      - name: foliage
        geometry:
          - {mesh: {vertices: [[-0.0526, 0.0851, 0.1021], [0.0526, 0.0851, 0.1021], [-0.0526, -0.0851, 0.1021], [0.0526, -0.0851, 0.1021], [0, -0.0526, 0.2042], [0, 0.0526, 0.2042], [0, -0.0526, 0], [0, 0.0526, 0], [0.0851, 0, 0.039], [0.0851, 0, 0.1652], [-0.0851, 0, 0.039], [-0.0851, 0, 0.1652]], triangles: [[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4], [11, 10, 2], [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1]]}, origin: {xyz: [0, 0, 0.095], rpy: [0, 0, 0]}}
    joints:
      - {name: pot_to_foliage, type: fixed, parent: pot, child: foliage, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
  - name: book
    class: Book
    links:
      - name: body
        geometry:
          - {box: {size: [0.17, 0.026, 0.24]}, origin: {xyz: [0.005, 0, 0.12], rpy: [0, 0, 0]}}
          - {box: {size: [0.18, 0.004, 0.24]}, origin: {xyz: [0, 0.015, 0.12], rpy: [0, 0, 0]}}
          - {box: {size: [0.18, 0.004, 0.24]}, origin: {xyz: [0, -0.015, 0.12], rpy: [0, 0, 0]}}
  - name: binder
    class: Binder
    links:
      - name: body
        geometry:
          - {box: {size: [0.28, 0.05, 0.32]}, origin: {xyz: [0, 0, 0.16], rpy: [0, 0, 0]}}
          - {cylinder: {radius: 0.01, length: 0.3}, origin: {xyz: [-0.14, 0, 0.16], rpy: [0, 0, 0]}}
  - name: whiteboard
    class: Whiteboard
    links:
      - name: stand
        geometry:
          - {box: {size: [0.5, 0.06, 0.04]}, origin: {xyz: [0, 0.85, 0.02], rpy: [0, 0, 0]}}
          - {box: {size: [0.5, 0.06, 0.04]}, origin: {xyz: [0, -0.85, 0.02], rpy: [0, 0, 0]}}
          - {cylinder: {radius: 0.02, length: 1.88}, origin: {xyz: [0, 0.85, 0.98], rpy: [0, 0, 0]}}
          - {cylinder: {radius: 0.02, length: 1.88}, origin: {xyz: [0, -0.85, 0.98], rpy: [0, 0, 0]}}
      - name: board
        geometry:
          - {box: {size: [0.03, 1.6, 1]}, origin: {xyz: [0, 0, 1.35], rpy: [0, 0, 0]}}
    joints:
      - {name: stand_to_board, type: fixed, parent: stand, child: board, origin: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}
instances:
  - {name: room_1, model: room_s1, pose: {xyz: [0.1, 0.1, 0], rpy: [0, 0, 0]}}
  - {name: room_2, model: room_s2, pose: {xyz: [5.1, 0.1, 0], rpy: [0, 0, 0]}}
  - {name: room_3, model: room_s3, pose: {xyz: [10.1, 0.1, 0], rpy: [0, 0, 0]}}
  - {name: room_4, model: room_s4, pose: {xyz: [15.1, 0.1, 0], rpy: [0, 0, 0]}}
  - {name: room_5, model: room_s5, pose: {xyz: [25.1, 0.1, 0], rpy: [0, 0, 0]}}
  - {name: room_6, model: room_s6, pose: {xyz: [30.1, 0.1, 0], rpy: [0, 0, 0]}}
  - {name: room_7, model: room_s7, pose: {xyz: [36.1, 0.1, 0], rpy: [0, 0, 0]}}
  - {name: room_8, model: room_s8, pose: {xyz: [41.1, 0.1, 0], rpy: [0, 0, 0]}}
  - {name: room_9, model: room_s9, pose: {xyz: [44.1, 0.1, 0], rpy: [0, 0, 0]}}
  - {name: room_10, model: room_corridor, pose: {xyz: [0.1, 7.1, 0], rpy: [0, 0, 0]}}
  - {name: room_11, model: room_n1, pose: {xyz: [0.1, 10.1, 0], rpy: [0, 0, 0]}}
  - {name: room_12, model: room_n2, pose: {xyz: [5.1, 10.1, 0], rpy: [0, 0, 0]}}
  - {name: room_13, model: room_n3, pose: {xyz: [13.1, 10.1, 0], rpy: [0, 0, 0]}}
  - {name: room_14, model: room_n4, pose: {xyz: [18.1, 10.1, 0], rpy: [0, 0, 0]}}
  - {name: room_15, model: room_n5, pose: {xyz: [26.1, 10.1, 0], rpy: [0, 0, 0]}}
  - {name: room_16, model: room_n6, pose: {xyz: [31.1, 10.1, 0], rpy: [0, 0, 0]}}
  - {name: room_17, model: room_n7, pose: {xyz: [36.1, 10.1, 0], rpy: [0, 0, 0]}}
  - {name: room_18, model: room_n8, pose: {xyz: [40.1, 10.1, 0], rpy: [0, 0, 0]}}
  - {name: plant_straddle, model: plant, pose: {xyz: [2.5, 7, 0], rpy: [0, 0, 0.3]}}
  - {name: bin_straddle, model: bin, pose: {xyz: [15.5, 10, 0], rpy: [0, 0, 0]}}
  - {name: shelf_straddle, model: shelf, pose: {xyz: [10, 3.5, 0], rpy: [0, 0, 0]}}
  - {name: desk_fig11, model: desk, pose: {xyz: [1.3449, 2.102, 0], rpy: [0, 0, 0.25]}}
  - {name: chair_under_desk, model: office_chair, pose: {xyz: [1.8487, 2.2307, 0], rpy: [0, 0, -2.8916]}, joints: {swivel: 0}}
  - {name: teapot_on_desk, model: teapot, pose: {xyz: [1.3395, 2.5439, 0.75], rpy: [0, 0, 1.36]}}
  - {name: mug_fig11, model: mug, pose: {xyz: [1.2174, 1.4598, 0.75], rpy: [0, 0, -0.8413]}}
  - {name: laptop_1, model: laptop, pose: {xyz: [1.3029, 2.1626, 0.75], rpy: [0, 0, 0.282]}, joints: {lid_hinge: 1.8398}}
  - {name: conference_table_fig8, model: conference_table, pose: {xyz: [17.1072, 3.7716, 0], rpy: [0, 0, 1.5927]}}
  - {name: conference_chair_under, model: conference_chair, pose: {xyz: [17.4424, 4.4541, 0], rpy: [0, 0, -1.5489]}}
  - {name: conference_chair_away, model: conference_chair, pose: {xyz: [16.736, 4.7387, 0], rpy: [0, 0, 1.5927]}}
  - {name: conference_chair_1, model: conference_chair, pose: {xyz: [16.0427, 4.4235, 0], rpy: [0, 0, -1.5489]}}
  - {name: conference_chair_2, model: conference_chair, pose: {xyz: [18.1724, 2.7407, 0], rpy: [0, 0, 1.607]}}
  - {name: conference_chair_3, model: conference_chair, pose: {xyz: [17.4719, 3.1044, 0], rpy: [0, 0, 1.5927]}}
  - {name: conference_chair_opposite, model: conference_chair, pose: {xyz: [16.7787, 2.7892, 0], rpy: [0, 0, 1.5927]}}
  - {name: conference_chair_4, model: conference_chair, pose: {xyz: [16.1129, 2.8158, 0], rpy: [0, 0, 1.5197]}}
  - {name: teapot_hover, model: teapot, pose: {xyz: [16.0135, 3.8761, 1.24], rpy: [0, 0, -1.2329]}}
  - {name: mug_1, model: mug, pose: {xyz: [18.0003, 3.9, 0.74], rpy: [0, 0, 0.8203]}}
  - {name: mug_2, model: mug, pose: {xyz: [15.7909, 3.5909, 0.74], rpy: [0, 0, 3.0267]}}
  - {name: bottle_1, model: bottle, pose: {xyz: [16.9134, 3.464, 0.74], rpy: [0, 0, -2.9268]}}
  - {name: bottle_2, model: bottle, pose: {xyz: [16.6964, 3.4496, 0.74], rpy: [0, 0, 0.3016]}}
  - {name: cabinet_1, model: cabinet, pose: {xyz: [3.8468, 4.2957, 0], rpy: [0, 0, 1.4521]}, joints: {door_hinge: 0}}
  - {name: small_plant_1, model: small_plant, pose: {xyz: [3.6448, 4.3303, 1], rpy: [0, 0, -1.4539]}}
  - {name: desk_1, model: desk, pose: {xyz: [6.2416, 4.2778, 0], rpy: [0, 0, 1.3764]}}
  - {name: office_chair_1, model: office_chair, pose: {xyz: [6.5018, 5.2446, 0], rpy: [0, 0, -1.8706]}, joints: {swivel: 0.2317}}
  - {name: monitor_1, model: monitor, pose: {xyz: [5.9507, 4.1768, 0.75], rpy: [0, 0, 1.5825]}}
  - {name: keyboard_1, model: keyboard, pose: {xyz: [6.0749, 4.5435, 0.75], rpy: [0, 0, 1.2719]}}
  - {name: mug_3, model: mug, pose: {xyz: [6.7182, 4.2124, 0.75], rpy: [0, 0, -0.3764]}}
  - {name: desk_lamp_1, model: desk_lamp, pose: {xyz: [6.3857, 4.0394, 0.75], rpy: [0, 0, -0.6794]}}
  - {name: desk_2, model: desk, pose: {xyz: [11.4151, 5.505, 0], rpy: [0, 0, -0.0634]}}
  - {name: office_chair_2, model: office_chair, pose: {xyz: [12.4042, 5.4001, 0], rpy: [0, 0, -2.9541]}, joints: {swivel: 0.5242}}
  - {name: mouse_1, model: mouse, pose: {xyz: [11.5076, 5.8361, 0.75], rpy: [0, 0, 1.5843]}}
  - {name: desk_lamp_2, model: desk_lamp, pose: {xyz: [11.1247, 5.261, 0.75], rpy: [0, 0, -0.3634]}}
  - {name: small_plant_2, model: small_plant, pose: {xyz: [11.286, 4.8782, 0.75], rpy: [0, 0, -2.2089]}}
  - {name: whiteboard_1, model: whiteboard, pose: {xyz: [17.5803, 5.5714, 0], rpy: [0, 0, 1.6769]}}
  - {name: desk_l_1, model: desk_l, pose: {xyz: [27.6359, 3.1484, 0], rpy: [0, 0, 1.5697]}}
  - {name: office_chair_3, model: office_chair, pose: {xyz: [28.081, 4.1583, 0], rpy: [0, 0, -1.4827]}, joints: {swivel: -0.4233}}
  - {name: pc_1, model: pc, pose: {xyz: [28.6859, 3.1473, 0], rpy: [0, 0, 1.5697]}}
  - {name: monitor_2, model: monitor, pose: {xyz: [27.9784, 2.9372, 0.75], rpy: [0, 0, 1.7903]}}
  - {name: keyboard_2, model: keyboard, pose: {xyz: [27.1623, 3.3391, 0.75], rpy: [0, 0, 1.574]}}
  - {name: mouse_2, model: mouse, pose: {xyz: [27.8463, 3.4304, 0.75], rpy: [0, 0, 1.2364]}}
  - {name: mug_4, model: mug, pose: {xyz: [27.7665, 3.1242, 0.75], rpy: [0, 0, -0.0506]}}
  - {name: desk_lamp_3, model: desk_lamp, pose: {xyz: [27.1699, 4.1493, 0.75], rpy: [0, 0, -1.1765]}}
  - {name: bottle_3, model: bottle, pose: {xyz: [27.0905, 3.8484, 0.75], rpy: [0, 0, -0.5104]}}
  - {name: kitchen_counter_1, model: kitchen_counter, pose: {xyz: [32.4412, 3.9128, 0], rpy: [0, 0, 1.4506]}}
  - {name: coffee_machine_1, model: coffee_machine, pose: {xyz: [31.9428, 3.887, 0.92], rpy: [0, 0, 1.4371]}}
  - {name: mug_5, model: mug, pose: {xyz: [32.6051, 3.8741, 0.92], rpy: [0, 0, -2.2115]}}
  - {name: bottle_4, model: bottle, pose: {xyz: [32.7868, 3.7056, 0.92], rpy: [0, 0, 1.2671]}}
  - {name: desk_3, model: desk, pose: {xyz: [38.5575, 3.0891, 0], rpy: [0, 0, 1.704]}}
  - {name: office_chair_4, model: office_chair, pose: {xyz: [38.2947, 4.0238, 0], rpy: [0, 0, -1.6523]}, joints: {swivel: -0.5518}}
  - {name: pc_2, model: pc, pose: {xyz: [39.5982, 3.2286, 0], rpy: [0, 0, 1.704]}}
  - {name: monitor_3, model: monitor, pose: {xyz: [38.2022, 2.9003, 0.75], rpy: [0, 0, 1.7717]}}
  - {name: keyboard_3, model: keyboard, pose: {xyz: [38.3561, 3.2807, 0.75], rpy: [0, 0, 1.7122]}}
  - {name: mug_6, model: mug, pose: {xyz: [38.7792, 2.8829, 0.75], rpy: [0, 0, -1.3069]}}
  - {name: printer_1, model: printer, pose: {xyz: [43.2681, 6.5315, 0], rpy: [0, 0, -0.1032]}}
  - {name: desk_4, model: desk, pose: {xyz: [45.0327, 3.8123, 0], rpy: [0, 0, 0.05]}}
  - {name: office_chair_5, model: office_chair, pose: {xyz: [45.9879, 3.7551, 0], rpy: [0, 0, -3.0288]}, joints: {swivel: -0.1461}}
  - {name: pc_3, model: pc, pose: {xyz: [45.0852, 2.7636, 0], rpy: [0, 0, 0.05]}}
  - {name: mouse_3, model: mouse, pose: {xyz: [44.7401, 4.4014, 0.75], rpy: [0, 0, -2.1164]}}
  - {name: laptop_2, model: laptop, pose: {xyz: [44.9259, 4.1582, 0.75], rpy: [0, 0, 0.9215]}, joints: {lid_hinge: 1.725}}
  - {name: mug_7, model: mug, pose: {xyz: [44.8607, 3.6348, 0.75], rpy: [0, 0, -1.4301]}}
  - {name: desk_lamp_4, model: desk_lamp, pose: {xyz: [45.1845, 3.8886, 0.75], rpy: [0, 0, -1.9311]}}
  - {name: plant_1, model: plant, pose: {xyz: [7.1883, 9.3272, 0], rpy: [0, 0, 2.595]}}
  - {name: desk_5, model: desk, pose: {xyz: [6.3085, 11.0713, 0], rpy: [0, 0, -2.9461]}}
  - {name: office_chair_6, model: office_chair, pose: {xyz: [5.3584, 10.7519, 0], rpy: [0, 0, 0.1495]}, joints: {swivel: -0.1018}}
  - {name: pc_4, model: pc, pose: {xyz: [6.1045, 12.1013, 0], rpy: [0, 0, -2.9461]}}
  - {name: monitor_4, model: monitor, pose: {xyz: [6.5848, 10.6823, 0.75], rpy: [0, 0, -2.996]}}
  - {name: keyboard_4, model: keyboard, pose: {xyz: [6.2239, 10.9969, 0.75], rpy: [0, 0, -2.9309]}}
  - {name: mouse_4, model: mouse, pose: {xyz: [6.5079, 11.4008, 0.75], rpy: [0, 0, -1.3472]}}
  - {name: desk_l_2, model: desk_l, pose: {xyz: [9.3871, 13.7187, 0], rpy: [0, 0, 1.6785]}}
  - {name: office_chair_7, model: office_chair, pose: {xyz: [9.7264, 14.6637, 0], rpy: [0, 0, -1.7466]}, joints: {swivel: 0.4002}}
  - {name: pc_5, model: pc, pose: {xyz: [10.431, 13.8315, 0], rpy: [0, 0, 1.6785]}}
  - {name: monitor_5, model: monitor, pose: {xyz: [9.8354, 13.5324, 0.75], rpy: [0, 0, 1.8623]}}
  - {name: keyboard_5, model: keyboard, pose: {xyz: [9.4668, 13.8021, 0.75], rpy: [0, 0, 1.6051]}}
  - {name: mouse_5, model: mouse, pose: {xyz: [9.1506, 13.5963, 0.75], rpy: [0, 0, 0.1616]}}
  - {name: mug_8, model: mug, pose: {xyz: [8.7444, 14.4286, 0.75], rpy: [0, 0, -3.0719]}}
  - {name: desk_lamp_5, model: desk_lamp, pose: {xyz: [8.9799, 14.3313, 0.75], rpy: [0, 0, -2.8443]}}
  - {name: desk_l_3, model: desk_l, pose: {xyz: [16.3649, 16.2806, 0], rpy: [0, 0, 1.757]}}
  - {name: office_chair_8, model: office_chair, pose: {xyz: [16.5035, 17.3689, 0], rpy: [0, 0, -1.5713]}, joints: {swivel: -0.1079}}
  - {name: monitor_6, model: monitor, pose: {xyz: [16.3324, 16.0514, 0.75], rpy: [0, 0, 1.5681]}}
  - {name: keyboard_6, model: keyboard, pose: {xyz: [15.8279, 16.448, 0.75], rpy: [0, 0, 1.8147]}}
  - {name: mouse_6, model: mouse, pose: {xyz: [16.9645, 16.2005, 0.75], rpy: [0, 0, -0.1845]}}
  - {name: laptop_3, model: laptop, pose: {xyz: [15.717, 16.9391, 0.75], rpy: [0, 0, 0.1154]}, joints: {lid_hinge: 1.8792}}
  - {name: mug_9, model: mug, pose: {xyz: [16.8902, 16.4033, 0.75], rpy: [0, 0, -0.9748]}}
  - {name: whiteboard_2, model: whiteboard, pose: {xyz: [22.9273, 14.8424, 0], rpy: [0, 0, 3.1361]}}
  - {name: desk_6, model: desk, pose: {xyz: [27.1712, 15.4944, 0], rpy: [0, 0, 1.7545]}}
  - {name: office_chair_9, model: office_chair, pose: {xyz: [27.0347, 16.4207, 0], rpy: [0, 0, -1.6705]}, joints: {swivel: 0.2076}}
  - {name: pc_6, model: pc, pose: {xyz: [28.2035, 15.6861, 0], rpy: [0, 0, 1.7545]}}
  - {name: monitor_7, model: monitor, pose: {xyz: [26.9388, 15.2256, 0.75], rpy: [0, 0, 1.6222]}}
  - {name: mouse_7, model: mouse, pose: {xyz: [27.844, 15.4738, 0.75], rpy: [0, 0, -2.368]}}
  - {name: laptop_4, model: laptop, pose: {xyz: [27.605, 15.746, 0.75], rpy: [0, 0, 2.0063]}, joints: {lid_hinge: 1.7502}}
  - {name: mug_10, model: mug, pose: {xyz: [27.0214, 15.5186, 0.75], rpy: [0, 0, 2.3215]}}
  - {name: desk_lamp_6, model: desk_lamp, pose: {xyz: [26.9164, 15.6848, 0.75], rpy: [0, 0, 3.0428]}}
  - {name: desk_7, model: desk, pose: {xyz: [34.7298, 10.9374, 0], rpy: [0, 0, 1.4974]}}
  - {name: office_chair_10, model: office_chair, pose: {xyz: [34.7679, 11.456, 0], rpy: [0, 0, -1.6442]}, joints: {swivel: 0}}
  - {name: monitor_8, model: monitor, pose: {xyz: [35.0235, 10.725, 0.75], rpy: [0, 0, 1.4953]}}
  - {name: keyboard_7, model: keyboard, pose: {xyz: [35.1306, 11.0297, 0.75], rpy: [0, 0, 1.6134]}}
  - {name: desk_l_4, model: desk_l, pose: {xyz: [38.8343, 17.3429, 0], rpy: [0, 0, -1.6367]}}
  - {name: office_chair_11, model: office_chair, pose: {xyz: [38.3564, 16.373, 0], rpy: [0, 0, 1.4366]}, joints: {swivel: -0.3}}
  - {name: monitor_9, model: monitor, pose: {xyz: [39.0668, 17.4799, 0.75], rpy: [0, 0, -1.5459]}}
  - {name: keyboard_8, model: keyboard, pose: {xyz: [39.0369, 17.2481, 0.75], rpy: [0, 0, -1.5261]}}
  - {name: mouse_8, model: mouse, pose: {xyz: [38.3119, 17.6582, 0.75], rpy: [0, 0, 2.5307]}}
  - {name: mug_11, model: mug, pose: {xyz: [38.3758, 17.0922, 0.75], rpy: [0, 0, -2.425]}}
  - {name: phone_1, model: phone, pose: {xyz: [39.3437, 16.6289, 0.75], rpy: [0, 0, 0.5448]}}
  - {name: coffee_table_1, model: coffee_table, pose: {xyz: [41.9786, 11.9145, 0], rpy: [0, 0, -1.4921]}}
  - {name: sofa_1, model: sofa, pose: {xyz: [41.8999, 12.9114, 0], rpy: [0, 0, -1.4921]}}
  - {name: armchair_1, model: armchair, pose: {xyz: [43.1906, 11.8095, 0], rpy: [0, 0, -3.0629]}}
  - {name: mug_12, model: mug, pose: {xyz: [41.6302, 12.0971, 0.45], rpy: [0, 0, 0.0746]}}
  - {name: mug_13, model: mug, pose: {xyz: [42.092, 11.9631, 0.45], rpy: [0, 0, -1.862]}}
  - {name: mug_14, model: mug, pose: {xyz: [41.8543, 11.9801, 0.45], rpy: [0, 0, -0.9312]}}
  - {name: bottle_5, model: bottle, pose: {xyz: [42.409, 12.0451, 0.45], rpy: [0, 0, -0.5729]}}
  - {name: plant_2, model: plant, pose: {xyz: [3.4346, 1.5982, 0], rpy: [0, 0, 2.1507]}}
  - {name: plant_3, model: plant, pose: {xyz: [7.6805, 3.8558, 0], rpy: [0, 0, -1.6306]}}
  - {name: plant_4, model: plant, pose: {xyz: [10.9368, 3.6995, 0], rpy: [0, 0, 1.8953]}}
  - {name: plant_5, model: plant, pose: {xyz: [23.2871, 2.425, 0], rpy: [0, 0, 1.7773]}}
  - {name: cabinet_2, model: cabinet, pose: {xyz: [27.3616, 5.8482, 0], rpy: [0, 0, -1.4307]}, joints: {door_hinge: 0}}
  - {name: binder_1, model: binder, pose: {xyz: [27.0183, 5.7536, 1], rpy: [0, 0, -1.4388]}}
  - {name: fridge_1, model: fridge, pose: {xyz: [33.8444, 3.8202, 0], rpy: [0, 0, -1.6762]}, joints: {door_hinge: 0}}
  - {name: plant_6, model: plant, pose: {xyz: [39.5857, 1.2676, 0], rpy: [0, 0, -2.8137]}}
  - {name: shelf_1, model: shelf, pose: {xyz: [41.4972, 5.0977, 0], rpy: [0, 0, 0.0352]}}
  - {name: binder_2, model: binder, pose: {xyz: [41.5268, 4.9011, 0.1], rpy: [0, 0, 0.0341]}}
  - {name: binder_3, model: binder, pose: {xyz: [41.5256, 5.3249, 1.36], rpy: [0, 0, 0.1004]}}
  - {name: drawer_cabinet_1, model: drawer_cabinet, pose: {xyz: [46.0911, 5.503, 0], rpy: [0, 0, -1.4044]}, joints: {drawer_slide: 0.182}}
  - {name: small_plant_3, model: small_plant, pose: {xyz: [46.1581, 5.3993, 0.7], rpy: [0, 0, -0.1121]}}
  - {name: mug_15, model: mug, pose: {xyz: [46.1036, 5.6372, 0.7], rpy: [0, 0, 1.674]}}
  - {name: bin_1, model: bin, pose: {xyz: [32.1276, 9.447, 0], rpy: [0, 0, -2.6427]}}
  - {name: desk_8, model: desk, pose: {xyz: [2.1765, 13.2085, 0], rpy: [0, 0, -1.7084]}}
  - {name: office_chair_12, model: office_chair, pose: {xyz: [2.1729, 12.1627, 0], rpy: [0, 0, 1.2279]}, joints: {swivel: -0.1469}}
  - {name: pc_7, model: pc, pose: {xyz: [1.1364, 13.3524, 0], rpy: [0, 0, -1.7084]}}
  - {name: monitor_10, model: monitor, pose: {xyz: [1.9898, 13.4811, 0.75], rpy: [0, 0, -1.7082]}}
  - {name: keyboard_9, model: keyboard, pose: {xyz: [1.7715, 13.0857, 0.75], rpy: [0, 0, -1.6847]}}
  - {name: mouse_9, model: mouse, pose: {xyz: [2.4919, 13.3665, 0.75], rpy: [0, 0, 1.9355]}}
  - {name: mug_16, model: mug, pose: {xyz: [2.8776, 13.0002, 0.75], rpy: [0, 0, 1.5609]}}
  - {name: cabinet_3, model: cabinet, pose: {xyz: [6.8104, 15.8285, 0], rpy: [0, 0, -2.9592]}, joints: {door_hinge: 0}}
  - {name: small_plant_4, model: small_plant, pose: {xyz: [6.7348, 16.0775, 1], rpy: [0, 0, 1.4903]}}
  - {name: binder_4, model: binder, pose: {xyz: [6.868, 15.7415, 1], rpy: [0, 0, -3.0473]}}
  - {name: plant_7, model: plant, pose: {xyz: [13.9503, 15.0622, 0], rpy: [0, 0, 2.4115]}}
  - {name: round_table_1, model: round_table, pose: {xyz: [20.3952, 11.8204, 0], rpy: [0, 0, -1.4885]}}
  - {name: conference_chair_5, model: conference_chair, pose: {xyz: [19.6022, 11.3792, 0], rpy: [0, 0, 0.5077]}}
  - {name: conference_chair_6, model: conference_chair, pose: {xyz: [20.811, 11.0729, 0], rpy: [0, 0, 2.0785]}}
  - {name: conference_chair_7, model: conference_chair, pose: {xyz: [21.1701, 12.2514, 0], rpy: [0, 0, -2.6339]}}
  - {name: conference_chair_8, model: conference_chair, pose: {xyz: [19.9609, 12.601, 0], rpy: [0, 0, -1.0631]}}
  - {name: mug_17, model: mug, pose: {xyz: [20.2098, 11.8074, 0.75], rpy: [0, 0, -0.28]}}
  - {name: small_plant_5, model: small_plant, pose: {xyz: [20.3953, 11.6079, 0.75], rpy: [0, 0, -2.0057]}}
  - {name: drawer_cabinet_2, model: drawer_cabinet, pose: {xyz: [26.7536, 13.5753, 0], rpy: [0, 0, -0.1976]}, joints: {drawer_slide: 0}}
  - {name: small_plant_6, model: small_plant, pose: {xyz: [26.7015, 13.5879, 0.7], rpy: [0, 0, -2.2761]}}
  - {name: shelf_2, model: shelf, pose: {xyz: [31.8691, 10.5463, 0], rpy: [0, 0, 1.4911]}}
  - {name: binder_5, model: binder, pose: {xyz: [31.6331, 10.5813, 0.52], rpy: [0, 0, 1.5667]}}
  - {name: book_1, model: book, pose: {xyz: [32.1855, 10.5507, 0.52], rpy: [0, 0, 1.453]}}
  - {name: book_2, model: book, pose: {xyz: [31.8284, 10.5659, 0.94], rpy: [0, 0, 1.4175]}}
  - {name: bin_2, model: bin, pose: {xyz: [39.3862, 11.9505, 0], rpy: [0, 0, -2.671]}}
  - {name: shelf_wide_1, model: shelf_wide, pose: {xyz: [42.5899, 16.6881, 0], rpy: [0, 0, 1.6687]}}
  - {name: small_plant_7, model: small_plant, pose: {xyz: [42.8876, 16.6918, 0.08], rpy: [0, 0, 1.3454]}}
  - {name: binder_6, model: binder, pose: {xyz: [42.5369, 16.73, 0.08], rpy: [0, 0, 1.635]}}
  - {name: small_plant_8, model: small_plant, pose: {xyz: [41.9729, 16.6584, 0.08], rpy: [0, 0, -2.7105]}}
  - {name: book_3, model: book, pose: {xyz: [42.283, 16.6872, 0.45], rpy: [0, 0, 1.6178]}}
  - {name: small_plant_9, model: small_plant, pose: {xyz: [41.9288, 16.6796, 0.45], rpy: [0, 0, -3.0248]}}
  - {name: shelf_3, model: shelf, pose: {xyz: [2.9955, 2.5744, 0], rpy: [0, 0, -3.0056]}}
  - {name: book_4, model: book, pose: {xyz: [2.9788, 2.8302, 0.1], rpy: [0, 0, -3.0543]}}
  - {name: binder_7, model: binder, pose: {xyz: [3.0151, 2.3781, 0.1], rpy: [0, 0, -3.0592]}}
  - {name: book_5, model: book, pose: {xyz: [2.8756, 2.9088, 0.52], rpy: [0, 0, -3.0408]}}
  - {name: book_6, model: book, pose: {xyz: [2.9027, 2.7949, 0.52], rpy: [0, 0, -3.0089]}}
  - {name: small_plant_10, model: small_plant, pose: {xyz: [3.0063, 2.6111, 1.8], rpy: [0, 0, -0.1611]}}
  - {name: plant_8, model: plant, pose: {xyz: [9.1616, 4.4223, 0], rpy: [0, 0, 1.6867]}}
  - {name: bin_3, model: bin, pose: {xyz: [13.8909, 2.0608, 0], rpy: [0, 0, 0.1634]}}
  - {name: cabinet_4, model: cabinet, pose: {xyz: [16.6509, 1.5549, 0], rpy: [0, 0, 2.9754]}, joints: {door_hinge: 0.8443}}
  - {name: binder_8, model: binder, pose: {xyz: [16.7628, 1.7263, 1], rpy: [0, 0, 2.9758]}}
  - {name: shelf_4, model: shelf, pose: {xyz: [25.478, 4.9267, 0], rpy: [0, 0, 0.0501]}}
  - {name: book_7, model: book, pose: {xyz: [25.5052, 4.6202, 0.1], rpy: [0, 0, 0.007]}}
  - {name: small_plant_11, model: small_plant, pose: {xyz: [25.516, 4.801, 0.1], rpy: [0, 0, -2.2841]}}
  - {name: book_8, model: book, pose: {xyz: [25.4261, 4.7008, 1.36], rpy: [0, 0, 0.1202]}}
  - {name: book_9, model: book, pose: {xyz: [25.5684, 4.8221, 1.36], rpy: [0, 0, 0.0787]}}
  - {name: kitchen_table_1, model: kitchen_table, pose: {xyz: [31.0714, 5.6436, 0], rpy: [0, 0, 1.5393]}}
  - {name: stool_1, model: stool, pose: {xyz: [31.3567, 5.1744, 0], rpy: [0, 0, -0.1134]}}
  - {name: stool_2, model: stool, pose: {xyz: [30.749, 4.9373, 0], rpy: [0, 0, 1.2703]}}
  - {name: stool_3, model: stool, pose: {xyz: [31.3934, 6.3389, 0], rpy: [0, 0, -0.1465]}}
  - {name: mug_18, model: mug, pose: {xyz: [30.8834, 5.5987, 0.76], rpy: [0, 0, -0.0405]}}
  - {name: desk_9, model: desk, pose: {xyz: [39.2179, 5.6306, 0], rpy: [0, 0, 0.0574]}}
  - {name: office_chair_13, model: office_chair, pose: {xyz: [40.1683, 5.5356, 0], rpy: [0, 0, -2.947]}, joints: {swivel: -0.5186}}
  - {name: pc_8, model: pc, pose: {xyz: [39.2781, 4.5823, 0], rpy: [0, 0, 0.0574]}}
  - {name: monitor_11, model: monitor, pose: {xyz: [39.0966, 5.6239, 0.75], rpy: [0, 0, 0.0695]}}
  - {name: keyboard_10, model: keyboard, pose: {xyz: [39.3969, 5.3453, 0.75], rpy: [0, 0, 0.1216]}}
  - {name: mug_19, model: mug, pose: {xyz: [39.1796, 5.2282, 0.75], rpy: [0, 0, 2.2028]}}
  - {name: desk_lamp_7, model: desk_lamp, pose: {xyz: [39.3587, 6.1859, 0.75], rpy: [0, 0, 1.7551]}}
  - {name: cabinet_5, model: cabinet, pose: {xyz: [42.5848, 4.6417, 0], rpy: [0, 0, 1.529]}, joints: {door_hinge: 0}}
  - {name: desk_l_5, model: desk_l, pose: {xyz: [45.5572, 1.5101, 0], rpy: [0, 0, 0.1055]}}
  - {name: office_chair_14, model: office_chair, pose: {xyz: [46.1059, 1.2665, 0], rpy: [0, 0, -3.0361]}, joints: {swivel: 0}}
  - {name: laptop_5, model: laptop, pose: {xyz: [45.4685, 1.4138, 0.75], rpy: [0, 0, 2.3601]}, joints: {lid_hinge: 1.8322}}
  - {name: mug_20, model: mug, pose: {xyz: [46.2199, 2.1105, 0.75], rpy: [0, 0, 1.158]}}
  - {name: phone_2, model: phone, pose: {xyz: [46.0181, 2.2169, 0.75], rpy: [0, 0, -1.7387]}}
  - {name: plant_9, model: plant, pose: {xyz: [16.4961, 7.6522, 0], rpy: [0, 0, -1.756]}}
  - {name: desk_10, model: desk, pose: {xyz: [2.4285, 15.224, 0], rpy: [0, 0, -3.1013]}}
  - {name: office_chair_15, model: office_chair, pose: {xyz: [1.9089, 15.2031, 0], rpy: [0, 0, 0.0403]}, joints: {swivel: 0}}
  - {name: pc_9, model: pc, pose: {xyz: [2.3862, 16.2732, 0], rpy: [0, 0, -3.1013]}}
  - {name: monitor_12, model: monitor, pose: {xyz: [2.6509, 15.0494, 0.75], rpy: [0, 0, -2.9652]}}
  - {name: keyboard_11, model: keyboard, pose: {xyz: [2.274, 15.1369, 0.75], rpy: [0, 0, 3.1269]}}
  - {name: mug_21, model: mug, pose: {xyz: [2.4099, 14.7327, 0.75], rpy: [0, 0, -3.0702]}}
  - {name: plant_10, model: plant, pose: {xyz: [10.8751, 12.9414, 0], rpy: [0, 0, -3.0419]}}
  - {name: bin_4, model: bin, pose: {xyz: [17.6158, 10.429, 0], rpy: [0, 0, -0.5376]}}
  - {name: desk_11, model: desk, pose: {xyz: [19.5411, 14.2578, 0], rpy: [0, 0, -1.4287]}}
  - {name: conference_chair_9, model: conference_chair, pose: {xyz: [19.2813, 13.4086, 0], rpy: [0, 0, 1.7664]}}
  - {name: conference_chair_10, model: conference_chair, pose: {xyz: [20.0681, 13.4334, 0], rpy: [0, 0, 1.7872]}}
  - {name: laptop_6, model: laptop, pose: {xyz: [19.5577, 14.3955, 0.75], rpy: [0, 0, 1.4545]}, joints: {lid_hinge: 1.8527}}
  - {name: whiteboard_3, model: whiteboard, pose: {xyz: [28.2701, 12.0404, 0], rpy: [0, 0, 0.1618]}}
  - {name: plant_11, model: plant, pose: {xyz: [32.2758, 16.2894, 0], rpy: [0, 0, -0.1714]}}
  - {name: desk_12, model: desk, pose: {xyz: [37.7927, 11.6166, 0], rpy: [0, 0, -2.9555]}}
  - {name: office_chair_16, model: office_chair, pose: {xyz: [36.7423, 11.5643, 0], rpy: [0, 0, 0.3307]}, joints: {swivel: 0.3393}}
  - {name: monitor_13, model: monitor, pose: {xyz: [37.8581, 12.0141, 0.75], rpy: [0, 0, -2.6638]}}
  - {name: keyboard_12, model: keyboard, pose: {xyz: [37.5995, 11.6024, 0.75], rpy: [0, 0, -2.9644]}}
  - {name: mouse_10, model: mouse, pose: {xyz: [38.1025, 11.7296, 0.75], rpy: [0, 0, 2.4255]}}
  - {name: mug_22, model: mug, pose: {xyz: [37.5365, 11.2956, 0.75], rpy: [0, 0, 0.2007]}}
  - {name: phone_3, model: phone, pose: {xyz: [38.1153, 11.2562, 0.75], rpy: [0, 0, -0.3036]}}
  - {name: plant_12, model: plant, pose: {xyz: [40.4984, 16.572, 0], rpy: [0, 0, -2.9757]}}
  - {name: shelf_wide_2, model: shelf_wide, pose: {xyz: [3.8276, 0.6551, 0], rpy: [0, 0, -1.708]}}
  - {name: book_10, model: book, pose: {xyz: [4.1572, 0.5168, 0.08], rpy: [0, 0, -1.6467]}}
  - {name: small_plant_12, model: small_plant, pose: {xyz: [3.543, 0.7253, 0.45], rpy: [0, 0, -2.1899]}}
  - {name: book_11, model: book, pose: {xyz: [3.3128, 0.7094, 0.45], rpy: [0, 0, -1.6861]}}
  - {name: shelf_5, model: shelf, pose: {xyz: [6.4336, 2.2316, 0], rpy: [0, 0, 0.0239]}}
  - {name: book_12, model: book, pose: {xyz: [6.5212, 1.9382, 0.1], rpy: [0, 0, 0.0428]}}
  - {name: small_plant_13, model: small_plant, pose: {xyz: [6.4422, 2.2349, 0.52], rpy: [0, 0, -0.6094]}}
  - {name: book_13, model: book, pose: {xyz: [6.5173, 2.4527, 0.52], rpy: [0, 0, 0.009]}}
  - {name: book_14, model: book, pose: {xyz: [6.5356, 1.8895, 0.94], rpy: [0, 0, 0.0573]}}
  - {name: binder_9, model: binder, pose: {xyz: [6.4199, 2.3351, 0.94], rpy: [0, 0, -0.0179]}}
  - {name: cabinet_6, model: cabinet, pose: {xyz: [13.5008, 4.0784, 0], rpy: [0, 0, 0.0447]}, joints: {door_hinge: 0}}
  - {name: small_plant_14, model: small_plant, pose: {xyz: [13.4584, 3.9242, 1], rpy: [0, 0, -0.0321]}}
  - {name: binder_10, model: binder, pose: {xyz: [13.4975, 4.3867, 1], rpy: [0, 0, 0.083]}}
  - {name: bin_5, model: bin, pose: {xyz: [19.5148, 3.2982, 0], rpy: [0, 0, 1.2312]}}
  - {name: shelf_wide_3, model: shelf_wide, pose: {xyz: [25.942, 1.1962, 0], rpy: [0, 0, 0.1549]}}
  - {name: mug_23, model: mug, pose: {xyz: [26.1209, 0.6923, 0.08], rpy: [0, 0, 1.8722]}}
  - {name: binder_11, model: binder, pose: {xyz: [26.0064, 1.0747, 0.45], rpy: [0, 0, 0.2164]}}
  - {name: book_15, model: book, pose: {xyz: [25.9868, 1.4211, 0.45], rpy: [0, 0, 0.1177]}}
  - {name: book_16, model: book, pose: {xyz: [25.9894, 0.8486, 0.45], rpy: [0, 0, 0.209]}}
  - {name: book_17, model: book, pose: {xyz: [26.014, 1.1215, 0.82], rpy: [0, 0, 0.2019]}}
  - {name: bin_6, model: bin, pose: {xyz: [32.7576, 1.6157, 0], rpy: [0, 0, -0.8821]}}
  - {name: drawer_cabinet_3, model: drawer_cabinet, pose: {xyz: [37.6182, 1.9473, 0], rpy: [0, 0, 1.7448]}, joints: {drawer_slide: 0}}
  - {name: shelf_6, model: shelf, pose: {xyz: [42.7685, 1.5559, 0], rpy: [0, 0, -3.0638]}}
  - {name: mug_24, model: mug, pose: {xyz: [42.7946, 1.7091, 0.1], rpy: [0, 0, 0.9605]}}
  - {name: binder_12, model: binder, pose: {xyz: [42.7401, 1.418, 0.1], rpy: [0, 0, 3.1405]}}
  - {name: binder_13, model: binder, pose: {xyz: [42.778, 1.6012, 0.52], rpy: [0, 0, -3.0612]}}
  - {name: book_18, model: book, pose: {xyz: [42.7951, 1.2831, 0.52], rpy: [0, 0, -2.9947]}}
  - {name: binder_14, model: binder, pose: {xyz: [42.7862, 1.5046, 0.94], rpy: [0, 0, -3.0661]}}
  - {name: small_plant_15, model: small_plant, pose: {xyz: [42.6942, 1.6958, 0.94], rpy: [0, 0, -2.7587]}}
  - {name: cabinet_7, model: cabinet, pose: {xyz: [47.0685, 5.1686, 0], rpy: [0, 0, -1.7167]}, joints: {door_hinge: 0}}
  - {name: small_plant_16, model: small_plant, pose: {xyz: [46.9607, 5.16, 1], rpy: [0, 0, 1.0266]}}
  - {name: whiteboard_4, model: whiteboard, pose: {xyz: [43.9039, 8.0256, 0], rpy: [0, 0, -1.6792]}}
  - {name: bin_7, model: bin, pose: {xyz: [1.7853, 16.5029, 0], rpy: [0, 0, 0.7781]}}
  - {name: plant_13, model: plant, pose: {xyz: [11.8497, 15.9302, 0], rpy: [0, 0, 1.3154]}}
  - {name: plant_14, model: plant, pose: {xyz: [16.9109, 12.5476, 0], rpy: [0, 0, -2.1187]}}
  - {name: desk_13, model: desk, pose: {xyz: [21.6506, 14.2869, 0], rpy: [0, 0, 1.5482]}}
  - {name: conference_chair_11, model: conference_chair, pose: {xyz: [22.1, 15.1174, 0], rpy: [0, 0, -1.4883]}}
  - {name: conference_chair_12, model: conference_chair, pose: {xyz: [21.2474, 15.0455, 0], rpy: [0, 0, -1.6232]}}
  - {name: book_19, model: book, pose: {xyz: [21.4714, 14.055, 0.75], rpy: [0, 0, -1.5432]}}
  - {name: shelf_wide_4, model: shelf_wide, pose: {xyz: [27.0964, 11.6941, 0], rpy: [0, 0, 0.0035]}}
  - {name: book_20, model: book, pose: {xyz: [27.1394, 11.072, 0.08], rpy: [0, 0, -0.0147]}}
  - {name: book_21, model: book, pose: {xyz: [27.0192, 11.8714, 0.08], rpy: [0, 0, 0.0403]}}
  - {name: binder_15, model: binder, pose: {xyz: [27.1055, 11.6381, 0.08], rpy: [0, 0, -0.0167]}}
  - {name: book_22, model: book, pose: {xyz: [27.1141, 11.4676, 0.45], rpy: [0, 0, -0.0209]}}
  - {name: mug_25, model: mug, pose: {xyz: [27.1665, 11.1738, 0.45], rpy: [0, 0, 1.3649]}}
  - {name: book_23, model: book, pose: {xyz: [27.1257, 10.9888, 0.82], rpy: [0, 0, 0.0164]}}
  - {name: book_24, model: book, pose: {xyz: [27.1506, 11.0855, 0.82], rpy: [0, 0, -0.0699]}}
  - {name: book_25, model: book, pose: {xyz: [27.1178, 12.1494, 0.82], rpy: [0, 0, -0.0561]}}
  - {name: desk_l_6, model: desk_l, pose: {xyz: [34.0641, 14.4446, 0], rpy: [0, 0, -3.0545]}}
  - {name: office_chair_17, model: office_chair, pose: {xyz: [33.126, 14.6747, 0], rpy: [0, 0, -0.0832]}, joints: {swivel: -0.014}}
  - {name: mouse_11, model: mouse, pose: {xyz: [33.7768, 14.6088, 0.75], rpy: [0, 0, -3.0666]}}
  - {name: laptop_7, model: laptop, pose: {xyz: [34.1378, 14.11, 0.75], rpy: [0, 0, -1.5692]}, joints: {lid_hinge: 1.633}}
  - {name: mug_26, model: mug, pose: {xyz: [34.0621, 15.1139, 0.75], rpy: [0, 0, 0.8003]}}
  - {name: plant_15, model: plant, pose: {xyz: [38.723, 11.9227, 0], rpy: [0, 0, 2.4005]}}
  - {name: bin_8, model: bin, pose: {xyz: [41.5596, 14.9104, 0], rpy: [0, 0, 1.8988]}}
  - {name: desk_14, model: desk, pose: {xyz: [1.9786, 5.0532, 0], rpy: [0, 0, -1.6086]}}
  - {name: office_chair_18, model: office_chair, pose: {xyz: [1.959, 4.5336, 0], rpy: [0, 0, 1.533]}, joints: {swivel: 0}}
  - {name: monitor_14, model: monitor, pose: {xyz: [1.9085, 5.2024, 0.75], rpy: [0, 0, -1.3625]}}
  - {name: keyboard_13, model: keyboard, pose: {xyz: [1.438, 4.8444, 0.75], rpy: [0, 0, -1.6511]}}
  - {name: mug_27, model: mug, pose: {xyz: [2.0025, 4.7828, 0.75], rpy: [0, 0, -0.6355]}}
  - {name: cabinet_8, model: cabinet, pose: {xyz: [7.1306, 2.6737, 0], rpy: [0, 0, -0.1444]}, joints: {door_hinge: 1.317}}
  - {name: small_plant_17, model: small_plant, pose: {xyz: [7.1842, 2.6305, 1], rpy: [0, 0, -2.4619]}}
  - {name: shelf_wide_5, model: shelf_wide, pose: {xyz: [11.9667, 1.5168, 0], rpy: [0, 0, -1.6941]}}
  - {name: binder_16, model: binder, pose: {xyz: [11.9509, 1.5292, 0.08], rpy: [0, 0, -1.7405]}}
  - {name: book_26, model: book, pose: {xyz: [12.2786, 1.4161, 0.08], rpy: [0, 0, -1.6655]}}
  - {name: book_27, model: book, pose: {xyz: [11.3574, 1.6558, 0.82], rpy: [0, 0, -1.6716]}}
  - {name: book_28, model: book, pose: {xyz: [12.5191, 1.3862, 0.82], rpy: [0, 0, -1.6489]}}
  - {name: book_29, model: book, pose: {xyz: [12.4467, 1.5373, 0.82], rpy: [0, 0, -1.7266]}}
  - {name: drawer_cabinet_4, model: drawer_cabinet, pose: {xyz: [21.8256, 2.5693, 0], rpy: [0, 0, -0.1998]}, joints: {drawer_slide: 0}}
relations:
  - name: object_in_room
    test: in
    subject: {class: Object, geometry: aabb2d}
    object: {class: Room, geometry: aabb2d}
    mode: strict
  - name: object_in_room_3d
    test: inside
    subject: {class: Object, geometry: aabb3d}
    object: {class: Room, geometry: body}
    mode: strict
  - name: object_intersects_room
    test: intersects
    subject: {class: Object, geometry: obb3d}
    object: {class: Room, geometry: body}
  - name: room_contains_plant
    test: contains
    subject: {class: Room, geometry: hull2d}
    object: {class: Plant, geometry: hull2d}
    mode: strict
  - name: object_on_table
    test: "on"
    subject: {class: Object, geometry: aabb3d}
    object: {class: Table, geometry: aabb3d}
    gap: 0.02
  - name: mug_on_table
    test: "on"
    subject: {class: Mug, geometry: aabb3d}
    object: {class: Table, geometry: aabb3d}
    gap: 0.02
  - name: monitor_on_desk
    test: "on"
    subject: {class: Monitor, geometry: aabb3d}
    object: {class: DeskTable, geometry: aabb3d}
    gap: 0.02
  - name: laptop_on_table
    test: "on"
    subject: {class: Laptop, geometry: aabb3d}
    object: {class: Table, geometry: aabb3d}
    gap: 0.02
  - name: teapot_on_table
    test: "on"
    subject: {class: Teapot, geometry: aabb3d}
    object: {class: Table, geometry: aabb3d}
    gap: 0.02
  - name: teapot_above_table
    test: above
    subject: {class: Teapot, geometry: aabb3d}
    object: {class: Table, geometry: aabb3d}
    model: projection
    mode: strict
    scale: 1
  - name: item_on_shelf_board
    test: "on"
    subject: {class: Object, geometry: aabb3d}
    object: {class: Shelf, geometry: aabb3d}
    gap: 0.02
    per_link: true
  - name: chair_near_table
    test: within_range
    subject: {class: Chair, geometry: position2d}
    object: {class: Table, geometry: hull2d}
    range: 1
  - name: chair_in_front_of_table
    test: in_front_of
    subject: {class: Chair, geometry: obb2d}
    object: {class: Table, geometry: obb2d}
    model: projection
    mode: relaxed
    scale: 1
  - name: table_behind_chair
    test: behind
    subject: {class: Table, geometry: obb2d}
    object: {class: Chair, geometry: obb2d}
    model: projection
    mode: relaxed
    scale: 1
  - name: chair_table_boxes_intersect
    test: intersects
    subject: {class: Chair, geometry: obb3d}
    object: {class: Table, geometry: obb3d}
  - name: chair_table_links_intersect
    test: intersects
    subject: {class: Chair, geometry: obb3d}
    object: {class: Table, geometry: obb3d}
    per_link: true
  - name: mug_near_office_chair
    test: within_range
    subject: {class: Mug, geometry: hull3d}
    object: {class: OfficeChair, geometry: hull3d}
    range: 1
  - name: rides_on_table
    test: "on"
    subject: {class: Object, geometry: aabb3d}
    object: {class: Table, geometry: aabb3d}
    gap: 0.02
    bind: true
  - name: rides_on_storage
    test: "on"
    subject: {class: Object, geometry: aabb3d}
    object: {class: Storage, geometry: aabb3d}
    gap: 0.02
    bind: true
  - name: stored_in_storage
    test: inside
    subject: {class: Object, geometry: aabb3d}
    object: {class: Storage, geometry: aabb3d}
    mode: strict
    bind: true
rules:
  - 'ComputerLab(r) :- Room(r), count(p : object_in_room(p, r), PC(p)) >= 3.'
  - 'Office(r) :- Room(r), object_in_room(d, r), DeskTable(d), not ComputerLab(r).'
  - 'ConferenceRoom(r) :- Room(r), object_in_room(t, r), ConferenceTable(t), count(c : object_in_room(c, r), Chair(c)) >= 4.'
  - 'Kitchen(r) :- Room(r), object_in_room(f, r), Fridge(f).'
  - 'StorageRoom(r) :- Room(r), object_in_room(s, r), Storage(s), not Office(r), not ComputerLab(r), not ConferenceRoom(r), not Kitchen(r).'
  - 'Workplace(d) :- DeskTable(d), chair_near_table(c, d), monitor_on_desk(m, d).'
  - 'in_room(x, r) :- object_in_room(x, r).'
  - 'in_room(x, r) :- object_on_table(x, t), in_room(t, r).'
  - 'occupied(d) :- DeskTable(d), laptop_on_table(l, d).'
  - 'free_desk(d, r) :- Workplace(d), in_room(d, r), not occupied(d).'
