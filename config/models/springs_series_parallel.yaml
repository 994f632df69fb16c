# A 10 kg mass on a 1000 N/m spring in parallel with two 2000 N/m springs in series
# (q = displacement, m): series 1/(1/2000 + 1/2000) = 1000 N/m, parallel 1000 + 1000 = 2000 N/m.
name: springs in series and in parallel
coordinate: linear
elements:
  - {type: mass, value: 10.0}
  - type: parallel
    elements:
      - {type: spring, value: 1000.0}
      - type: series
        elements:
          - {type: spring, value: 2000.0}
          - {type: spring, value: 2000.0}
  - {type: damper, value: 20.0}
