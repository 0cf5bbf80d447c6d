# expect: multiple-documents 5:1
netspec: 1
name: bad
rate_hz: 15
---
netspec: 1
