//! CSV tool paths (`x,y,z,i,j,k[,feed]`) read into the same program view as CLSF.

use crate::fixture;

use nalgebra::Vector3;
use trimule::formats::{AxisSource, Feed, read_cl_csv};

#[test]
fn a_csv_path_is_one_operation_with_one_move() {
    let p = read_cl_csv(&fixture("path_feed.csv")).unwrap();
    assert_eq!(p.points.len(), 3);
    assert_eq!(p.operations.len(), 1);
    let op = &p.operations[0];
    assert_eq!((op.name.as_deref(), op.line, op.points.clone()), (None, 2, 0..3));
    assert_eq!(op.moves.len(), 1);
    assert_eq!(op.moves[0].points, 0..3);
    assert_eq!(
        p.points.iter().map(|q| (q.record, q.line)).collect::<Vec<_>>(),
        [(0, 2), (1, 4), (2, 5)]
    );
    let q = &p.points[1];
    assert_eq!(q.position, Vector3::new(5.0, 0.0, 10.0));
    assert_eq!(q.axis, Vector3::new(0.0, 0.2588190, 0.9659258));
    assert_eq!((q.axis_source, q.rapid, q.generated), (AxisSource::Written, false, false));
    assert_eq!(p.points[2].feed, Some(Feed::PerMinute(450.0)));

    // Columns in any order, CRLF, no feed column.
    let p = read_cl_csv(&fixture("path_no_feed.csv")).unwrap();
    assert_eq!(p.points[1].position, Vector3::new(2.0, 2.0, 3.0));
    assert_eq!(p.points[1].axis, Vector3::new(0.0, 0.6, 0.8));
    assert_eq!(p.points[1].feed, None);
}

#[test]
fn csv_errors_name_line_and_column() {
    let cases: &[(&[u8], &str)] = &[
        (b"", "line 1: empty input: expected the header x,y,z,i,j,k"),
        (b"x,y,z,i,j,k\n", "line 2: no points: expected rows of numbers after the header"),
        (
            b"x,y,z,i,j,k\n0,0,0,0,0,1\n1,2x,0,0,0,1\n",
            "line 3, column y: expected a number, found \"2x\"",
        ),
        (b"x,y,z,i,j,k\n0,NaN,0,0,0,1\n", "line 2, column y: NaN is not a finite number"),
        (b"x,y,z,i,j,k\n0,0,1e999,0,0,1\n", "line 2, column z: 1e999 is not a finite number"),
        (
            b"x,y,z,i,j,k\n0,0,0,0,0,0\n",
            "line 2, column i: the tool axis (0,0,0) has zero length: expected a direction",
        ),
        (b"x,y,z,i,j,k,feed\n0,0,0,0,0,1,-5\n", "line 2, column feed: the feed -5 is negative"),
        (b"x,y,z,i,j,k\n0,0,0,0,0\n", "line 2: expected 6 fields (x,y,z,i,j,k), found 5"),
        (
            b"x,y,z,i,j,w\n",
            "line 1, column 6: unknown column \"w\": the header must be x,y,z,i,j,k",
        ),
        (
            b"x,y,z,i,j,k,feed\n0,0,0,0,0,1\n",
            "line 2: expected 7 fields (x,y,z,i,j,k,feed), found 6",
        ),
    ];
    for (text, message) in cases {
        let e = read_cl_csv(text).unwrap_err();
        assert_eq!(e.to_string(), *message, "{}", String::from_utf8_lossy(text));
    }
    let e = read_cl_csv(b"x,y,z,i,j,k\n0,0,\xff,0,0,1\n").unwrap_err();
    assert!(e.to_string().contains("UTF-8") && e.line == 2, "{e}");
}
