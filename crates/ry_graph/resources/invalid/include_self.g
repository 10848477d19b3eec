Include: <include_self.g>
