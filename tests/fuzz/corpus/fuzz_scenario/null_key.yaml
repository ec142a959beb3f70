sim: ~
~: 1
