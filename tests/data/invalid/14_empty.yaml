# expect: empty-file 1:1
