sim: "a\nb"
