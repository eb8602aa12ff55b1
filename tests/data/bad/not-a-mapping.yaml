# a list, not a mapping
- name: tiny
- plane: sagittal
