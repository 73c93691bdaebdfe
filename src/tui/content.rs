//! What the panes and the help say, as styled lines built from the state: the view-model the
//! views draw and the layout measures.

pub mod help;
pub mod panes;
