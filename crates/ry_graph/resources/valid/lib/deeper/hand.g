hand: { mesh: <hand.obj> }
finger (hand): { joint: transX }
finger2 (hand): { joint: transX, mimic: finger, mimic_shape: finger }
Edit world: { touched_by_include }   # an included file's edits see the includer's nodes
