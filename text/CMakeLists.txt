# text/: input echoed in one-line error messages (escaped, cut short) and numbers in their
# shortest form. A leaf: no dependencies.
kickbench_library(kb_text)
