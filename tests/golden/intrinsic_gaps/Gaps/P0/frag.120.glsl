#version 120

float _294;

uniform vec4 Globals[6];
varying vec2 v_TEXCOORD0;

void main()
{
    float _199 = v_TEXCOORD0.x * 4.0 + (-2.0);
    float _235 = _199 * 1.33333337306976318359375;
    vec3 _207 = (vec3(_294, v_TEXCOORD0.y, 1.0) * 3.0) - vec3(1.5);
    vec3 _252 = _207 * vec3(1.4285714626312255859375);
    float _211 = v_TEXCOORD0.x - 0.5;
    float _216 = v_TEXCOORD0.y - Globals[0].x;
    gl_FragData[0] = vec4(((-0.75) * (sign(_235) * floor(abs(_235))) + _199) + 0.5, (_207 - ((sign(_252) * floor(abs(_252))) * 0.699999988079071044921875)).y + 0.5, (((_211 < 0.0) || (_216 < 0.0)) ? 0.0 : pow(_216, 2.0)) * 0.300000011920928955078125 + max(_211, 0.0), 1.0);
}

