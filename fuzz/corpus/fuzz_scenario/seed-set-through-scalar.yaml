#set name.x=1
name: c
