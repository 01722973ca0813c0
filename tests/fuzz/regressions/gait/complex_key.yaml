# Thesis ing]
? stance_duration_s:
stance_duration_s: 1.3
