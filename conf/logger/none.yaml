# No experiment tracker (ahc-evaluate's default).
kind: none
