//! The emission of a robot's link-frame functions, `frame_placement`, `frame_jacobian` and `frame_bias`, each one
//! body of blocks nested as the kinematic tree, so that the emitted size grows linearly with the links.
//!
//! Each link is a block holding the statements that its frame needs and its ancestors' do not; a call runs the
//! blocks from the root to its frame's and returns there. Only a branching of the tree nests a block (`if` the
//! frame lies in that child's subtree), so a serial chain is one straight body with an early return per link. One
//! arm per frame, as before, repeated the kinematics of every ancestor in each arm: a 100-link chain's three
//! functions were 7.6 million tokens, two thirds of its expansion.
//!
//! The Jacobian's entries are not emitted one by one (6 n per frame, quadratic again): the blocks record each
//! velocity's column (its axis and point, [`Column`]) as they reach it, and a loop fills the frame's columns along
//! its path to the root, `axis × (p − point)` for a rotation as the symbolic Jacobian computes it.
//!
//! Invariants: the frames keep `FRAMES`' order (the file's); block b encloses exactly its subtree's blocks, which
//! are the depth-first positions `b..end[b]`.

use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;

use super::dynamics::{Column, Dynamics};
use super::tree::Tree;
use crate::emit::table::{matrix, vector};
use crate::emit::{Loads, Nested, SharedEmission, arg};
use crate::program::NodeId;

/// A link of the tree as a block of the frame functions.
struct Block {
    /// The enclosing block, the parent link's.
    parent: Option<usize>,
    /// The frame of the link, `None` for the world a floating base floats in.
    frame: Option<usize>,
    /// The velocities whose columns the link's parent joint adds.
    columns: Vec<usize>,
    /// The end of the block's subtree among the depth-first positions.
    end: usize,
    /// The blocks it encloses, its child links'.
    children: Vec<usize>,
}

/// The program outputs of every link frame and the blocks they are emitted in.
pub(crate) struct FrameOutputs {
    /// Each frame's placement: R by rows, then p.
    placements: Vec<Vec<NodeId>>,
    /// Each frame's bias J̇ v.
    biases: Vec<Vec<NodeId>>,
    /// Each frame's origin p.
    origins: Vec<Vec<NodeId>>,
    /// Each velocity's column: the axis, then the point.
    columns: Vec<Vec<NodeId>>,
    /// Whether each velocity's column turns about its point (see [`Column`]).
    about_point: Vec<bool>,
    /// The links as blocks, in depth-first order from the root.
    blocks: Vec<Block>,
    /// Each frame's block.
    at: Vec<usize>,
    /// Each frame's last velocity on its path from the root, the number of velocities for none.
    last: Vec<usize>,
    /// The velocity before each on its path from the root, the number of velocities for none.
    previous: Vec<usize>,
}

impl FrameOutputs {
    /// The frames of `dynamics`, the robot `tree`'s.
    pub(crate) fn of(dynamics: &Dynamics, tree: &Tree) -> FrameOutputs {
        let frames = &dynamics.frames;
        let nv = dynamics.n;
        let frame_of_link: Vec<Option<usize>> =
            tree.links.iter().map(|l| frames.iter().position(|f| f.name == l.name)).collect();
        // Depth-first positions from the root, children in the joints' order.
        let mut child_joints: Vec<Vec<usize>> = vec![Vec::new(); tree.links.len()];
        for (k, joint) in tree.joints.iter().enumerate() {
            child_joints[tree.link(&joint.parent)].push(k);
        }
        let mut blocks: Vec<Block> = Vec::with_capacity(tree.links.len());
        let mut stack: Vec<(usize, Option<usize>, Option<usize>)> = vec![(tree.root, None, None)];
        while let Some((link, parent, joint)) = stack.pop() {
            let b = blocks.len();
            let columns = joint
                .and_then(|k| tree.coordinate[k].map(|c| (c..c + tree.joints[k].nv()).collect()))
                .unwrap_or_default();
            blocks.push(Block { parent, frame: frame_of_link[link], columns, end: b, children: Vec::new() });
            if let Some(p) = parent {
                blocks[p].children.push(b);
            }
            for &k in child_joints[link].iter().rev() {
                stack.push((tree.link(&tree.joints[k].child), Some(b), Some(k)));
            }
        }
        for b in (0..blocks.len()).rev() {
            let end = blocks[b].children.iter().map(|&c| blocks[c].end).max().unwrap_or(b + 1);
            blocks[b].end = end;
        }
        let mut at = vec![0; frames.len()];
        let mut previous = vec![nv; nv];
        let mut last = vec![nv; frames.len()];
        let mut last_of_block = vec![nv; blocks.len()];
        for b in 0..blocks.len() {
            let mut before = blocks[b].parent.map_or(nv, |p| last_of_block[p]);
            for &c in &blocks[b].columns {
                previous[c] = before;
                before = c;
            }
            last_of_block[b] = before;
            if let Some(f) = blocks[b].frame {
                at[f] = b;
                last[f] = before;
            }
        }
        let column = |c: &Column| c.axis.iter().chain(&c.point).copied().collect();
        FrameOutputs {
            placements: frames
                .iter()
                .map(|f| f.rotation.iter().flatten().chain(&f.translation).copied().collect())
                .collect(),
            biases: frames.iter().map(|f| f.bias.to_vec()).collect(),
            origins: frames.iter().map(|f| f.translation.to_vec()).collect(),
            columns: dynamics.columns.iter().map(column).collect(),
            about_point: dynamics.columns.iter().map(|c| c.about_point).collect(),
            blocks,
            at,
            last,
            previous,
        }
    }

    /// Every output the frame functions emit.
    pub(crate) fn outputs(&self) -> impl Iterator<Item = &[NodeId]> {
        self.placements.iter().chain(&self.biases).chain(&self.origins).chain(&self.columns).map(Vec::as_slice)
    }

    /// `frame_placement`, `frame_jacobian` and `frame_bias` over q of `nq` coordinates and v of `nv` velocities.
    pub(crate) fn functions(
        &self,
        private: &TokenStream,
        shared: &SharedEmission<'_>,
        loads: &Loads<'_>,
        (nq, nv): (usize, usize),
    ) -> TokenStream {
        let (q, qd) = (arg("q"), arg("qd"));
        let frame = arg("frame");
        let count = self.at.len();
        let placement = self.body(shared, loads, &|f| self.placements[f].clone(), &|f, v| {
            let _ = f;
            let (r, p) = (matrix(private, 3, 3, &v[..9]), vector(private, &v[9..]));
            quote!(return #private::Some((#r, #p));)
        });
        let bias = self.body(shared, loads, &|f| self.biases[f].clone(), &|_, v| {
            let b = vector(private, v);
            quote!(return #private::Some(#b);)
        });
        let jacobian = self.jacobian(private, shared, loads, nv);
        let configuration = quote!(#private::SVector<T, #nq>);
        let velocity = quote!(#private::SVector<T, #nv>);
        quote! {
            /// The placement of a link frame (an index into `FRAMES`) in the world: its rotation (link to world)
            /// and its origin; `None` for an index beyond the frames.
            #[must_use]
            pub fn frame_placement(&self, #frame: usize, #q: &#configuration) -> #private::Option<(#private::SMatrix<T, 3, 3>, #private::SVector<T, 3>)> {
                if #frame >= #count {
                    return #private::None;
                }
                #placement
                #private::None
            }

            /// The world-aligned Jacobian of a link frame's origin: rows 0–2 map the velocities to the origin's
            /// linear velocity, rows 3–5 to the link's angular velocity, both in world axes (Pinocchio's
            /// `LOCAL_WORLD_ALIGNED`); `None` for an index beyond the frames.
            #[must_use]
            pub fn frame_jacobian(&self, #frame: usize, #q: &#configuration) -> #private::Option<#private::SMatrix<T, 6, #nv>> {
                if #frame >= #count {
                    return #private::None;
                }
                #jacobian
            }

            /// The bias J̇ v of a link frame, rows as in [`frame_jacobian`](Self::frame_jacobian): the origin's
            /// linear and the link's angular acceleration when the accelerations are zero, so that the frame's
            /// acceleration is J v̇ + J̇ v; `None` for an index beyond the frames.
            #[must_use]
            pub fn frame_bias(&self, #frame: usize, #q: &#configuration, #qd: &#velocity) -> #private::Option<#private::SVector<T, 6>> {
                if #frame >= #count {
                    return #private::None;
                }
                #bias
                #private::None
            }
        }
    }

    /// The body of `frame_jacobian`: the blocks record the columns and break out with the frame's origin, and a
    /// loop fills the columns of the frame's path.
    fn jacobian(
        &self,
        private: &TokenStream,
        shared: &SharedEmission<'_>,
        loads: &Loads<'_>,
        nv: usize,
    ) -> TokenStream {
        let frame = arg("frame");
        let (axes, points, origin) = (arg("axes"), arg("points"), arg("origin"));
        let label = syn::Lifetime::new("'__frames", Span::mixed_site());
        let count = self.at.len();
        let blocks = self.nested_body(
            shared,
            loads,
            &|b| {
                let mut outputs = self.blocks[b].frame.map(|f| self.origins[f].clone()).unwrap_or_default();
                outputs.extend(self.blocks[b].columns.iter().flat_map(|&c| self.columns[c].iter().copied()));
                outputs
            },
            &|b, v| {
                let block = &self.blocks[b];
                let split = if block.frame.is_some() { 3 } else { 0 };
                let (p, columns) = v.split_at(split);
                let records = block.columns.iter().zip(columns.chunks(6)).map(|(&c, v)| {
                    let (a, x) = (&v[..3], &v[3..]);
                    quote!(#axes[#c] = [#(#a),*]; #points[#c] = [#(#x),*];)
                });
                let exit = block.frame.map(|f| quote!(if #frame == #f { break #label [#(#p),*]; }));
                quote!(#(#records)* #exit)
            },
        );
        if nv == 0 {
            return quote! {
                let _: [T; 3] = #label: { #blocks return #private::None; };
                #private::Some(#private::SMatrix::<T, 6, 0>::zeros())
            };
        }
        let last: Vec<Literal> = self.last.iter().map(|&c| Literal::usize_unsuffixed(c)).collect();
        let previous: Vec<Literal> = self.previous.iter().map(|&c| Literal::usize_unsuffixed(c)).collect();
        let about = &self.about_point;
        let (jacobian, column, w, x) = (arg("jacobian"), arg("column"), arg("w"), arg("x"));
        let (arm, turn, linear) = (arg("arm"), arg("turn"), arg("linear"));
        let (last_table, previous_table, about_table) = (
            Ident::new("__LAST", Span::mixed_site()),
            Ident::new("__PREVIOUS", Span::mixed_site()),
            Ident::new("__ABOUT_POINT", Span::mixed_site()),
        );
        quote! {
            // Each frame's last velocity on its path from the root, the velocity before each, and whether each
            // column turns about its point.
            const #last_table: [usize; #count] = [#(#last),*];
            const #previous_table: [usize; #nv] = [#(#previous),*];
            const #about_table: [bool; #nv] = [#(#about),*];
            let mut #axes: [[T; 3]; #nv] = [[#private::constant::<T>(0.0); 3]; #nv];
            let mut #points: [[T; 3]; #nv] = #axes;
            let #origin: [T; 3] = #label: {
                #blocks
                return #private::None;
            };
            let mut #jacobian = #private::SMatrix::<T, 6, #nv>::zeros();
            let mut #column: usize = #last_table[#frame];
            while #column < #nv {
                let (#w, #x) = (#axes[#column], #points[#column]);
                let #arm = if #about_table[#column] {
                    [#origin[0] - #x[0], #origin[1] - #x[1], #origin[2] - #x[2]]
                } else {
                    #origin
                };
                let #turn = [
                    #w[1] * #arm[2] - #w[2] * #arm[1],
                    #w[2] * #arm[0] - #w[0] * #arm[2],
                    #w[0] * #arm[1] - #w[1] * #arm[0],
                ];
                let #linear = if #about_table[#column] { #turn } else { [#x[0] + #turn[0], #x[1] + #turn[1], #x[2] + #turn[2]] };
                #jacobian[(0, #column)] = #linear[0];
                #jacobian[(1, #column)] = #linear[1];
                #jacobian[(2, #column)] = #linear[2];
                #jacobian[(3, #column)] = #w[0];
                #jacobian[(4, #column)] = #w[1];
                #jacobian[(5, #column)] = #w[2];
                #column = #previous_table[#column];
            }
            #private::Some(#jacobian)
        }
    }

    /// A body returning, at each frame f's block, `exit(f, its outputs' locals)` of the outputs `outputs(f)`.
    fn body(
        &self,
        shared: &SharedEmission<'_>,
        loads: &Loads<'_>,
        outputs: &dyn Fn(usize) -> Vec<NodeId>,
        exit: &dyn Fn(usize, &[Ident]) -> TokenStream,
    ) -> TokenStream {
        let frame = arg("frame");
        self.nested_body(shared, loads, &|b| self.blocks[b].frame.map(outputs).unwrap_or_default(), &|b, v| match self
            .blocks[b]
            .frame
        {
            Some(f) => {
                let exit = exit(f, v);
                quote!(if #frame == #f { #exit })
            }
            None => TokenStream::new(),
        })
    }

    /// The blocks' statements nested as the tree, each block's `after(block, its outputs' locals)` after its
    /// statements; a block other than its parent's last child runs only for a frame of its subtree.
    fn nested_body(
        &self,
        shared: &SharedEmission<'_>,
        loads: &Loads<'_>,
        outputs: &dyn Fn(usize) -> Vec<NodeId>,
        after: &dyn Fn(usize, &[Ident]) -> TokenStream,
    ) -> TokenStream {
        let steps: Vec<Vec<NodeId>> = (0..self.blocks.len()).map(outputs).collect();
        let step_slices: Vec<&[NodeId]> = steps.iter().map(Vec::as_slice).collect();
        let parents: Vec<Option<usize>> = self.blocks.iter().map(|b| b.parent).collect();
        let Nested { declarations, mut blocks, outputs } = shared.nested(&step_slices, &parents, loads);
        let branches = self.blocks.iter().any(|b| b.children.len() > 1);
        let position = arg("position");
        let mut body = declarations;
        if branches {
            let at: Vec<Literal> = self.at.iter().map(|&b| Literal::usize_unsuffixed(b)).collect();
            let frame = arg("frame");
            let table = Ident::new("__POSITION", Span::mixed_site());
            let count = at.len();
            body.extend(quote! {
                // Each frame's depth-first position among the links.
                const #table: [usize; #count] = [#(#at),*];
                let #position: usize = #table[#frame];
            });
        }
        // The blocks from the innermost out: each is its statements, its exit, then its children.
        let mut written: Vec<TokenStream> = vec![TokenStream::new(); self.blocks.len()];
        for b in (0..self.blocks.len()).rev() {
            let mut tokens = std::mem::take(&mut blocks[b]);
            tokens.extend(after(b, &outputs[b]));
            let children = &self.blocks[b].children;
            for (k, &c) in children.iter().enumerate() {
                let inner = std::mem::take(&mut written[c]);
                if k + 1 < children.len() {
                    let end = self.blocks[c].end;
                    tokens.extend(quote!(if (#c..#end).contains(&#position) { #inner }));
                } else {
                    tokens.extend(inner);
                }
            }
            written[b] = tokens;
        }
        body.extend(written.into_iter().next().unwrap_or_default());
        body
    }
}
